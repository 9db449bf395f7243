// Volume-averaged momentum of the fluid mixture (interstitial U):
//   d(eps rho U)/dt + div(rhoPhi U) - div(eps muEff (grad U + dev2 grad U^T))
//     = -eps grad p_rgh - eps (g.x) grad rho + eps sigma kappa grad alpha1
//       + Ksl (Us - U)
// with muEff = mu + rho nut (nut = 0 when laminar)
const volScalarField epsMuEff
(
    "epsMuEff",
    voidfraction*(mixture.mu() + rho*turbulence->nut())
);

// No viscous stress through the gate's faces: its shear takes their place
fvVectorMatrix UEqn
(
    fvm::ddt(rhoEps, U)
  + fvm::div(rhoPhi, U)
  - fvm::laplacian(gate.blocked(fvc::interpolate(epsMuEff)), U)
  - fvc::div
    (
        gate.blocked
        (
            mesh.Sf() & fvc::interpolate(epsMuEff*dev2(T(fvc::grad(U))))
        )
    )
  + fvm::Sp(Ksl, U)
  - KslUs
  + gate.shear(epsMuEff, U)
);

UEqn.relax();

if (pimple.momentumPredictor())
{
    solve
    (
        UEqn
     ==
        voidfraction*reconstruct
        (
            gate.blocked
            (
                (
                    gate.surfaceTensionForce()
                  - ghf*fvc::snGrad(rho)
                  - fvc::snGrad(p_rgh)
                )*mesh.magSf()
            )
        )
    );
}
