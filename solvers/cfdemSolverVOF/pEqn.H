// Pressure with particles (thesis Eq. 4-14): div(phi) + d(eps)/dt = 0 for
// the superficial flux phi = eps_f U_f . Sf, so the Laplacian coefficient
// is eps_f^2 / A.
{
    const volScalarField rAU("rAU", 1.0/UEqn.A());
    const surfaceScalarField epsf("epsf", fvc::interpolate(voidfraction));
    const surfaceScalarField DpFree
    (
        "DpFree", sqr(epsf)*fvc::interpolate(rAU)
    );

    // Zero on the gate's faces: no flux through the plate. DpFree, never
    // zero, is the one to divide by.
    surfaceScalarField Dp("Dp", DpFree);
    gate.block(Dp);

    volVectorField HbyA(constrainHbyA(rAU*UEqn.H(), U, p_rgh));

    const surfaceScalarField phig
    (
        (gate.surfaceTensionForce() - ghf*fvc::snGrad(rho))
       *Dp*mesh.magSf()
    );

    surfaceScalarField phiHbyA("phiHbyA", epsf*fvc::flux(HbyA) + phig);
    gate.block(phiHbyA);

    if (p_rgh.needReference())
    {
        adjustPhi(phiHbyA, U, p_rgh);
    }

    constrainPressure(p_rgh, U, phiHbyA, Dp, MRF);

    while (pimple.correctNonOrthogonal())
    {
        fvScalarMatrix p_rghEqn
        (
            fvm::laplacian(Dp, p_rgh)
         ==
            fvc::div(phiHbyA) + fvc::ddt(voidfraction)
        );

        p_rghEqn.setReference(pRefCell, getRefCellValue(p_rgh, pRefCell));
        p_rghEqn.solve(mesh.solver(p_rgh.select(pimple.finalInnerIter())));

        if (pimple.finalNonOrthogonalIter())
        {
            phi = phiHbyA - p_rghEqn.flux();
            p_rgh.relax();
            U = HbyA
              + rAU*voidfraction
               *fvc::reconstruct((phig - p_rghEqn.flux())/DpFree);
            U.correctBoundaryConditions();
        }
    }

    {
        const volScalarField contErr(fvc::div(phi) + fvc::ddt(voidfraction));
        const scalar dt = runTime.deltaTValue();
        Info<< "continuity error (with d(eps)/dt): sum local = "
            << dt*mag(contErr)().weightedAverage(mesh.V()).value() << endl;
    }

    p == p_rgh + rho*gh;

    if (p_rgh.needReference())
    {
        p += dimensionedScalar
        (
            "p", p.dimensions(), pRefValue - getRefCellValue(p, pRefCell)
        );
        p_rgh = p - rho*gh;
    }
}
