// The pressure equation's coefficients (pEqn.H), built once an outer
// iteration: they depend on the momentum matrix's diagonal, the drag, the void
// fraction, the density and the interface, none of which a corrector changes
// (built in each, they took a fifth of the still-water bead run's pressure
// phase once faceReconstruct.H had taken the reconstructions' part; the
// results are identical to the bit).
const volScalarField rAU("rAU", 1.0/UEqn.A());
const surfaceScalarField epsf("epsf", fvc::interpolate(voidfraction));
// The face's 1/A. With faceDrag the drag enters it at the face, as the
// resistance to the superficial flux Ksl/eps^2 interpolated: each cell's
// drag split between its faces, so that the bed's pressure drop is the
// sum of its cells' (Darcy's law in series). The particles then see the
// velocity whose drag sums to what the faces take from the fluid (Useen,
// pEqn.H). The cell form (1/A interpolated with Ksl inside) lets the cell
// velocity drift from the face flux wherever Ksl jumps from cell to cell:
// by up to 40 % in a packed bed, whose pressure drop then came out 0.82
// of Ergun's with Ergun's own drag law, and a bead settled 1.8 % too fast.
const surfaceScalarField rAUf
(
    "rAUf",
    faceDrag
  ? 1.0
   /(
        fvc::interpolate(UEqn.A() - Ksl)
      + sqr(epsf)*fvc::interpolate(Ksl/sqr(voidfraction))
    )
  : fvc::interpolate(rAU)
);
const surfaceScalarField DpFree("DpFree", sqr(epsf)*rAUf);

// Zero on the gate's faces: no flux through the plate. DpFree, never
// zero, is the one to divide by.
surfaceScalarField Dp("Dp", DpFree);
gate.block(Dp);

const surfaceScalarField phig
(
    (gate.surfaceTensionForce() - ghf*fvc::snGrad(rho))
   *Dp*mesh.magSf()
);
