#include "SchillerNaumann.H"
#include "addToRunTimeSelectionTable.H"
#include "mathematicalConstants.H"

#include <algorithm>
#include <cmath>

namespace Foam
{
namespace dragModels
{

defineTypeNameAndDebug(SchillerNaumann, 0);
addToRunTimeSelectionTable(dragModel, SchillerNaumann, dictionary);


scalar SchillerNaumann::beta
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

} // End namespace dragModels
} // End namespace Foam
