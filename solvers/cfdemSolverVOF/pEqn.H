// Pressure with particles (thesis Eq. 4-14): div(phi) + d(eps)/dt = 0 for
// the superficial flux phi = eps_f U_f . Sf, so the Laplacian coefficient
// is eps_f^2 / A (pCoeffs.H). One corrector.
{
    const volVectorField H(UEqn.H());
    volVectorField HbyA(constrainHbyA(rAU*H, U, p_rgh));

    surfaceScalarField phiHbyA("phiHbyA", epsf*fvc::flux(HbyA) + phig);
    if (faceDrag)
    {
        // H over the face's own A, with the face's inertia from its own
        // flux of the last step. H holds rhoEps^o U^o / dt at the cells, and
        // U^o is reconstruct(phi^o) / eps: interpolated back to the faces it
        // loses the part of the flux that carried each cell's d(eps)/dt, so
        // every step the pressure had to set that flux going again from
        // rest. That impulse, once per step, held a flowing bed back the
        // harder the shorter the step (the small submerged collapse ran out
        // 0.215 / 0.165 / 0.092 at T = 4 for CFD steps of 4e-4 / 1e-4 /
        // 2e-5 s; with the flux's own inertia 0.269 / 0.271 / 0.283:
        // docs/physics.md).
        const surfaceScalarField faceFlux
        (
            epsf*rAUf
           *(
                (fvc::interpolate(H) & mesh.Sf())
              + faceInertia()
            )
          + phig
        );
        // On the inner faces and the processor faces between ranks; the
        // other patches keep HbyA's values, which carry the velocity
        // boundary conditions
        phiHbyA.primitiveFieldRef() = faceFlux.primitiveField();
        forAll(phiHbyA.boundaryField(), patchi)
        {
            if (phiHbyA.boundaryField()[patchi].coupled())
            {
                phiHbyA.boundaryFieldRef()[patchi] = faceFlux.boundaryField()[patchi];
            }
        }
    }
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
            if (faceDrag)
            {
                // The cell velocity the flux carries; and the one the
                // particles see (seenVelocity.H)
                U = reconstruct(phi)/voidfraction;
                Useen = seenVelocity(reconstruct, epsf, phi, voidfraction);
            }
            else
            {
                U = HbyA
                  + rAU*voidfraction
                   *reconstruct((phig - p_rghEqn.flux())/DpFree);
            }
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
