#include "Gidaspow.H"
#include "addToRunTimeSelectionTable.H"
#include "mathematicalConstants.H"

#include <algorithm>
#include <cmath>

namespace Foam
{
namespace dragModels
{

defineTypeNameAndDebug(Gidaspow, 0);
addToRunTimeSelectionTable(dragModel, Gidaspow, dictionary);


scalar Gidaspow::beta
(
    scalar d, scalar rhoMixture, scalar mu, scalar eps, scalar magUr
) const
{
    // Gidaspow's exchange coefficient K (per unit volume, on the interstitial
    // slip) shared among the n = (1 - eps)/Vp particles of that volume:
    // beta = K Vp/(1 - eps), written so that eps -> 1 stays finite. With the
    // fluid's eps grad p this gives Ergun's pressure drop in a packed bed.
    const scalar rho = std::max(rhoMixture, VSMALL);   // see DiFelice
    const scalar Vp = constant::mathematical::pi/6*pow3(d);
    if (eps < 0.8)
    {
        // Ergun: K = 150 (1-eps)^2 mu/(eps d^2) + 1.75 (1-eps) rho |Ur|/d
        return Vp*(150*(1 - eps)*mu/(eps*sqr(d)) + 1.75*rho*magUr/d);
    }
    // Wen & Yu: K = 3/4 Cd eps (1-eps) rho |Ur|/d eps^-2.65 with
    // Cd = 24/(eps Re)(1 + 0.15 (eps Re)^0.687), 0.44 above eps Re = 1000
    const scalar epsRe = eps*rho*d*magUr/mu;
    // Cd |Ur|, finite when the slip vanishes
    const scalar CdUr = epsRe < 1000
      ? 24*mu/(eps*rho*d)*(1 + 0.15*std::pow(epsRe, 0.687))
      : 0.44*magUr;
    return Vp*0.75*CdUr*rho/d*std::pow(eps, -1.65);
}

} // End namespace dragModels
} // End namespace Foam
