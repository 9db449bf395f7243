Info<< "Reading field p_rgh\n" << endl;
volScalarField p_rgh
(
    IOobject("p_rgh", runTime.timeName(), mesh,
        IOobject::MUST_READ, IOobject::AUTO_WRITE),
    mesh
);

Info<< "Reading field U (interstitial fluid velocity)\n" << endl;
volVectorField U
(
    IOobject("U", runTime.timeName(), mesh,
        IOobject::MUST_READ, IOobject::AUTO_WRITE),
    mesh
);

// Fluid volume / cell volume; rebuilt from the particles every step (read
// only where a run resumes: the filtered void fraction the fluid saw)
volScalarField voidfraction
(
    IOobject("voidfraction", runTime.timeName(), mesh,
        IOobject::READ_IF_PRESENT, IOobject::AUTO_WRITE),
    mesh,
    dimensionedScalar("one", dimless, 1.0),
    "zeroGradient"
);
voidfraction.oldTime();

// Superficial volume flux eps U . Sf
surfaceScalarField phi
(
    IOobject("phi", runTime.timeName(), mesh,
        IOobject::READ_IF_PRESENT, IOobject::AUTO_WRITE),
    fvc::interpolate(voidfraction)*fvc::flux(U)
);
// Its old time kept: the face form's inertia is the face's own (pEqn.H)
phi.oldTime();

Info<< "Reading transportProperties\n" << endl;
immiscibleIncompressibleTwoPhaseMixture mixture(U, phi);

volScalarField& alpha1(mixture.alpha1());
volScalarField& alpha2(mixture.alpha2());
const dimensionedScalar& rho1 = mixture.rho1();
const dimensionedScalar& rho2 = mixture.rho2();

// laminar or RAS (constant/turbulenceProperties), as in interFoam; it is
// driven by the superficial flux phi
autoPtr<incompressible::turbulenceModel> turbulence
(
    incompressible::turbulenceModel::New(U, phi, mixture)
);

volScalarField rho
(
    IOobject("rho", runTime.timeName(), mesh,
        IOobject::NO_READ, IOobject::NO_WRITE),
    alpha1*rho1 + alpha2*rho2
);

// eps*rho with its old time, for ddt(eps rho U)
volScalarField rhoEps
(
    IOobject("rhoEps", runTime.timeName(), mesh,
        IOobject::NO_READ, IOobject::NO_WRITE),
    rho*voidfraction
);
rhoEps.oldTime();

surfaceScalarField alphaPhi1
(
    IOobject("alphaPhi1", runTime.timeName(), mesh,
        IOobject::NO_READ, IOobject::NO_WRITE),
    phi*fvc::interpolate(alpha1)
);

surfaceScalarField rhoPhi
(
    IOobject("rhoPhi", runTime.timeName(), mesh,
        IOobject::NO_READ, IOobject::NO_WRITE),
    fvc::interpolate(rho)*phi
);

// Particle drag on the fluid: Ksl (Us - U), Ksl implicit
volScalarField Ksl
(
    IOobject("Ksl", runTime.timeName(), mesh,
        IOobject::NO_READ, IOobject::AUTO_WRITE),
    mesh,
    dimensionedScalar(dimDensity/dimTime, Zero),
    "zeroGradient"
);

volVectorField KslUs
(
    IOobject("KslUs", runTime.timeName(), mesh,
        IOobject::NO_READ, IOobject::NO_WRITE),
    mesh,
    dimensionedVector(dimDensity*dimVelocity/dimTime, Zero),
    "zeroGradient"
);

#include "readGravitationalAcceleration.H"
#include "readhRef.H"
#include "gh.H"

volScalarField p
(
    IOobject("p", runTime.timeName(), mesh,
        IOobject::NO_READ, IOobject::AUTO_WRITE),
    p_rgh + rho*gh
);

label pRefCell = 0;
scalar pRefValue = 0.0;
setRefCell(p, p_rgh, pimple.dict(), pRefCell, pRefValue);

// How the drag enters the face flux and the cell velocity: see pEqn.H. Each
// case says which (no default: the two give different pressure drops)
const bool faceDrag(pimple.dict().get<bool>("faceDrag"));
// A column full of water (the fluidised bed) has no interface to move: with
// freeSurface no, alpha1 stays 1 and the phase solve is left out. It is a
// tenth of a bead run, and in a full column only drifted alpha1 from 1 by
// 1e-4. Each case says which; a case that is not all water is refused
const bool freeSurface(pimple.dict().get<bool>("freeSurface"));
if (!freeSurface)
{
    scalar lo = gMin(alpha1.primitiveField());
    scalar hi = gMax(alpha1.primitiveField());
    forAll(alpha1.boundaryField(), patchi)
    {
        lo = min(lo, gMin(alpha1.boundaryField()[patchi]));
        hi = max(hi, gMax(alpha1.boundaryField()[patchi]));
    }
    if (lo < 1 - SMALL || hi > 1 + SMALL)
    {
        FatalErrorInFunction
            << "freeSurface no (fvSolution, PIMPLE) needs water everywhere,"
            << " alpha1 = 1 in the cells and on the patches; here it ranges"
            << " from " << lo << " to " << hi << exit(FatalError);
    }
}
// A cell's vector from its faces' fluxes, the mesh's part built once
// (faceReconstruct.H)
const faceReconstruct reconstruct(mesh);
// The fluid velocity the particles' drag sees with faceDrag (seenVelocity.H),
// here from the flux and the void fraction as read. A resumed run hands the
// particles at its first coupling the velocity the uninterrupted run had
// handed them: U there would be another force, and a face-form run resumed
// from a restart left the uninterrupted one's path (the suite's kill test)
volVectorField Useen
(
    IOobject("Useen", runTime.timeName(), mesh,
        IOobject::NO_READ, IOobject::NO_WRITE),
    U
);
if (faceDrag)
{
    Useen = seenVelocity(reconstruct, fvc::interpolate(voidfraction), phi, voidfraction);
}
Info<< "Drag in the pressure equation: "
    << (faceDrag ? "at the faces, U from the flux" : "in the cells' 1/A") << nl << endl;

if (p_rgh.needReference())
{
    p += dimensionedScalar
    (
        "p", p.dimensions(), pRefValue - getRefCellValue(p, pRefCell)
    );
    p_rgh = p - rho*gh;
}

mesh.setFluxRequired(p_rgh.name());
mesh.setFluxRequired(alpha1.name());

#include "createMRF.H"
