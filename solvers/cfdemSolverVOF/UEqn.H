// Volume-averaged momentum of the fluid mixture (interstitial U):
//   d(eps rho U)/dt + div(rhoPhi U) - div(eps mu grad U)
//     = -eps grad p_rgh - eps (g.x) grad rho + eps sigma kappa grad alpha1
//       + Ksl (Us - U)
const volScalarField epsMu("epsMu", voidfraction*mixture.mu());

fvVectorMatrix UEqn
(
    fvm::ddt(rhoEps, U)
  + fvm::div(rhoPhi, U)
  - fvm::laplacian(fvc::interpolate(epsMu), U)
  - fvc::div(epsMu*dev2(T(fvc::grad(U))))
  + fvm::Sp(Ksl, U)
  - KslUs
);

UEqn.relax();

if (pimple.momentumPredictor())
{
    solve
    (
        UEqn
     ==
        voidfraction*fvc::reconstruct
        (
            (
                mixture.surfaceTensionForce()
              - ghf*fvc::snGrad(rho)
              - fvc::snGrad(p_rgh)
            )*mesh.magSf()
        )
    );
}
