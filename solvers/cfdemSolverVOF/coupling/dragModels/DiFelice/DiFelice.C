#include "DiFelice.H"
#include "addToRunTimeSelectionTable.H"
#include "mathematicalConstants.H"

#include <algorithm>
#include <cmath>

namespace Foam
{
namespace dragModels
{

defineTypeNameAndDebug(DiFelice, 0);
addToRunTimeSelectionTable(dragModel, DiFelice, dictionary);


scalar DiFelice::beta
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

} // End namespace dragModels
} // End namespace Foam
