#include "dragModel.H"
#include "error.H"
#include "mathematicalConstants.H"

#include <cmath>

namespace Foam
{

autoPtr<dragModel> dragModel::New(const dictionary& dict)
{
    const word model(dict.getOrDefault<word>("dragModel", "DiFelice"));
    if (model == "DiFelice")
    {
        return autoPtr<dragModel>(new DiFeliceDrag());
    }
    if (model == "SchillerNaumann")
    {
        return autoPtr<dragModel>(new SchillerNaumannDrag());
    }
    FatalIOErrorInFunction(dict)
        << "Unknown dragModel '" << model << "' in " << dict.name()
        << ". Choose DiFelice or SchillerNaumann." << exit(FatalIOError);
    return nullptr;
}


scalar DiFeliceDrag::beta
(
    scalar d, scalar rhoMixture, scalar mu, scalar eps, scalar magUr
) const
{
    // MULES lets alpha1 overshoot [0, 1] slightly, so the mixture density
    // of an air cell can dip below zero: the drag needs a positive one
    // (rho cancels out of beta at low Re, so the floor changes nothing else)
    const scalar rho = std::max(rhoMixture, VSMALL);
    const scalar Re = std::max(eps*rho*d*magUr/mu, 1e-12);
    // Cd |Ur| written so that it stays finite when the slip vanishes
    const scalar sqrtCdUr =
        0.63*std::sqrt(magUr) + 4.8*std::sqrt(mu/(eps*rho*d));
    const scalar chi =
        3.7 - 0.65*std::exp(-0.5*sqr(1.5 - std::log10(Re)));
    return
        constant::mathematical::pi/8*rho*sqr(d)*sqr(sqrtCdUr)
       *std::pow(eps, 2 - chi);
}


scalar SchillerNaumannDrag::beta
(
    scalar d, scalar rho, scalar mu, scalar, scalar magUr
) const
{
    const scalar Re = rho*d*magUr/mu;
    if (Re < 1000)
    {
        // Cd |Ur| rho pi d^2/8 = 3 pi mu d (1 + 0.15 Re^0.687)
        return 3*constant::mathematical::pi*mu*d*(1 + 0.15*std::pow(Re, 0.687));
    }
    return constant::mathematical::pi/8*rho*sqr(d)*0.44*magUr;
}

} // End namespace Foam
