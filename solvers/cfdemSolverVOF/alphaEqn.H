// Phase transport with particles (thesis Eq. 4-15):
//   d(eps alpha1)/dt + div(alpha1 phi) + div(alpha1 (1 - alpha1) phir) = 0
// phi is the superficial flux, so the compression flux phir, built from it,
// already carries eps. MULES bounds alpha1 in [0, 1] with eps as "density".
{
    const dictionary& alphaControls = mesh.solverDict(alpha1.name());
    const scalar cAlpha(alphaControls.getOrDefault<scalar>("cAlpha", 1));
    const label nAlphaSubCycles
    (
        alphaControls.getOrDefault<label>("nAlphaSubCycles", 1)
    );
    if (nAlphaSubCycles != 1)
    {
        FatalErrorInFunction
            << "nAlphaSubCycles " << nAlphaSubCycles << " is not supported:"
            << " the void fraction is known only at whole CFD steps. Set it"
            << " to 1 and lower deltaT instead." << exit(FatalError);
    }

    const word alphaScheme("div(phi,alpha)");
    const word alpharScheme("div(phirb,alpha)");

    surfaceScalarField phic(mag(phi/mesh.magSf()));
    phic = min(cAlpha*phic, max(phic));
    const surfaceScalarField phir(phic*gate.nHatf());

    alphaPhi1 =
        fvc::flux(phi, alpha1, alphaScheme)
      + fvc::flux(-fvc::flux(-phir, alpha2, alpharScheme), alpha1, alpharScheme);

    MULES::explicitSolve
    (
        voidfraction, alpha1, phi, alphaPhi1,
        zeroField(), zeroField(), oneField(), zeroField()
    );

    alpha2 = 1.0 - alpha1;
    rhoPhi = alphaPhi1*(rho1 - rho2) + phi*rho2;

    #include "waterVolume.H"

    Info<< "Phase-1 volume fraction = "
        << alpha1.weightedAverage(mesh.Vsc()).value()
        << "  Min(alpha1) = " << min(alpha1).value()
        << "  Max(alpha1) = " << max(alpha1).value() << endl;
}
