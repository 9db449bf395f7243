#include "fluidGate.H"
#include "processorPolyPatch.H"
#include "syncTools.H"

namespace Foam
{

fluidGate::fluidGate
(
    const fvMesh& mesh,
    const immiscibleIncompressibleTwoPhaseMixture& mixture
)
:
    mesh_(mesh),
    mixture_(mixture),
    active_(false),
    x_(0),
    zBottom0_(0),
    zTop_(0),
    speed_(0),
    startTime_(0),
    planePatchFaces_(mesh.boundaryMesh().size()),
    coupled_(false),
    blockedPatch_(mesh.boundaryMesh().size()),
    anyBlocked_(false),
    zBottom_(0),
    sigma_("sigma", dimMass/sqr(dimTime), Zero)
{
    IOobject io
    (
        "fluidGateProperties", mesh.time().constant(), mesh,
        IOobject::READ_IF_PRESENT, IOobject::NO_WRITE
    );
    if (!io.typeHeaderOk<IOdictionary>(true))
    {
        return;
    }
    const IOdictionary d(io);
    active_ = d.getOrDefault<bool>("active", true);
    if (!active_)
    {
        return;
    }
    x_ = d.get<scalar>("x");
    zBottom0_ = d.get<scalar>("zBottom");
    zTop_ = d.get<scalar>("zTop");
    speed_ = d.get<scalar>("velocity");
    startTime_ = d.getOrDefault<scalar>("startTime", 0);

    const dictionary& transport = mixture;
    if (transport.isDict("sigma"))
    {
        FatalIOErrorInFunction(d)
            << "fluidGate: the interface correction at the plate needs a"
            << " constant sigma in transportProperties" << exit(FatalIOError);
    }
    sigma_ = dimensionedScalar("sigma", dimMass/sqr(dimTime), transport);

    // Faces whose normal is along x and whose centre is on the plane
    const scalar tol = 1e-6;
    const vectorField& Sf = mesh.faceAreas();
    const vectorField& Cf = mesh.faceCentres();
    auto inPlane = [&](const label facei)
    {
        return
            mag(Sf[facei].x()) > (1 - tol)*mag(Sf[facei])
         && mag(Cf[facei].x() - x_) <= tol;
    };

    DynamicList<label> faces;
    for (label facei = 0; facei < mesh.nInternalFaces(); ++facei)
    {
        if (inPlane(facei))
        {
            faces.append(facei);
        }
    }
    planeFaces_.transfer(faces);

    // Other boundary faces in the plane are walls already; only processor
    // faces separate two fluid cells
    label nProc = 0;
    label nProcOwned = 0;
    forAll(mesh.boundaryMesh(), patchi)
    {
        const polyPatch& pp = mesh.boundaryMesh()[patchi];
        if (!isA<processorPolyPatch>(pp))
        {
            continue;
        }
        forAll(pp, i)
        {
            if (inPlane(pp.start() + i))
            {
                faces.append(i);
            }
        }
        nProc += faces.size();
        if (refCast<const processorPolyPatch>(pp).owner())
        {
            nProcOwned += faces.size();  // count each face once
        }
        planePatchFaces_[patchi].transfer(faces);
    }
    coupled_ = returnReduce(nProc > 0, orOp<bool>());

    const label nPlane =
        returnReduce(planeFaces_.size() + nProcOwned, sumOp<label>());
    if (nPlane == 0)
    {
        FatalIOErrorInFunction(d)
            << "fluidGate: no mesh face with its normal along x lies at x = "
            << x_ << " (within " << tol << " m). Put the gate plane on cell"
            << " faces." << exit(FatalIOError);
    }
    Info<< "Fluid gate: plate at x = " << x_ << " on " << nPlane
        << " face(s) of the plane, z from " << zBottom0_ << " (rising at "
        << speed_ << " m/s from t = " << startTime_ << " s) to " << zTop_
        << (coupled_ ? "; the plane meets a processor boundary" : "")
        << endl;

    update();
    correctInterface();
}


void fluidGate::update()
{
    if (!active_)
    {
        return;
    }
    const scalar t = mesh_.time().value();
    zBottom_ = zBottom0_ + speed_*max(t - startTime_, scalar(0));

    DynamicList<label> faces;
    for (const label facei : planeFaces_)
    {
        if (covered(facei))
        {
            faces.append(facei);
        }
    }
    blocked_.transfer(faces);
    label n = blocked_.size();

    if (coupled_)
    {
        n += blockCoupled();
    }
    anyBlocked_ = returnReduce(n > 0, orOp<bool>());
}


label fluidGate::blockCoupled()
{
    // A face centre computed on each side of a processor boundary may differ
    // in the last bit: block a face if either side says so, so both agree
    const label nInternal = mesh_.nInternalFaces();
    labelList flag(mesh_.nBoundaryFaces(), 0);
    forAll(planePatchFaces_, patchi)
    {
        const label start = mesh_.boundaryMesh()[patchi].start();
        for (const label i : planePatchFaces_[patchi])
        {
            flag[start + i - nInternal] = covered(start + i);
        }
    }
    syncTools::syncBoundaryFaceList(mesh_, flag, maxEqOp<label>());

    label n = 0;
    DynamicList<label> faces;
    forAll(planePatchFaces_, patchi)
    {
        const label start = mesh_.boundaryMesh()[patchi].start();
        for (const label i : planePatchFaces_[patchi])
        {
            if (flag[start + i - nInternal])
            {
                faces.append(i);
            }
        }
        n += faces.size();
        blockedPatch_[patchi].transfer(faces);
    }
    return n;
}


void fluidGate::correctInterface()
{
    nHatf_.clear();
    stf_.clear();
    if (!anyBlocked_)
    {
        return;
    }

    const volScalarField& alpha1 = mixture_.alpha1();
    const surfaceScalarField alphaf(fvc::interpolate(alpha1));
    const vectorField& Sf = mesh_.faceAreas();
    const scalarField& V = mesh_.V();

    // Gauss gradient with the plate as a zero-gradient wall: on a blocked
    // face each side sees its own value instead of the interpolated one
    volVectorField gradAlpha(fvc::grad(alpha1, "nHat"));
    vectorField& g = gradAlpha.primitiveFieldRef();
    for (const label facei : blocked_)
    {
        const label o = mesh_.faceOwner()[facei];
        const label n = mesh_.faceNeighbour()[facei];
        g[o] += Sf[facei]*(alpha1[o] - alphaf[facei])/V[o];
        g[n] -= Sf[facei]*(alpha1[n] - alphaf[facei])/V[n];
    }
    forAll(blockedPatch_, patchi)
    {
        const label start = mesh_.boundaryMesh()[patchi].start();
        const scalarField& af = alphaf.boundaryField()[patchi];
        for (const label i : blockedPatch_[patchi])
        {
            const label c = mesh_.faceOwner()[start + i];
            g[c] += Sf[start + i]*(alpha1[c] - af[i])/V[c];
        }
    }
    gradAlpha.correctBoundaryConditions();

    const surfaceVectorField gradAlphaf(fvc::interpolate(gradAlpha));
    nHatf_.reset
    (
        new surfaceScalarField
        (
            "nHatf",
            (gradAlphaf/(mag(gradAlphaf) + mixture_.deltaN())) & mesh_.Sf()
        )
    );

    // Walls keep the mixture's values (contact angles); on the plate the
    // normal has no component through it (90 degrees)
    surfaceScalarField::Boundary& nb = nHatf_->boundaryFieldRef();
    forAll(nb, patchi)
    {
        if (!nb[patchi].coupled())
        {
            nb[patchi] = mixture_.nHatf().boundaryField()[patchi];
        }
    }
    block(nHatf_());

    const volScalarField K("kappaGate", -fvc::div(nHatf_()));
    stf_.reset
    (
        new surfaceScalarField
        (
            "surfaceTensionForce",
            fvc::interpolate(sigma_*K)*fvc::snGrad(alpha1)
        )
    );
    block(stf_());
}


vector fluidGate::velocity() const
{
    const bool moving =
        active_ && mesh_.time().value() > startTime_ && zBottom_ < zTop_;
    return vector(0, 0, moving ? speed_ : 0);
}


tmp<fvVectorMatrix> fluidGate::shear
(
    const volScalarField& epsMuEff,
    const volVectorField& U
) const
{
    volScalarField::Internal K
    (
        IOobject("Kgate", mesh_.time().timeName(), mesh_),
        mesh_,
        dimensionedScalar(epsMuEff.dimensions()/dimArea, Zero)
    );

    const vectorField& Sf = mesh_.faceAreas();
    const vectorField& Cf = mesh_.faceCentres();
    const vectorField& C = mesh_.cellCentres();
    const scalarField& V = mesh_.V();

    // Wall shear coefficient of the face on the cell: muEff |Sf| / d / V
    auto add = [&](const label celli, const label facei)
    {
        const scalar A = mag(Sf[facei]);
        const scalar d = mag((Sf[facei]/A) & (Cf[facei] - C[celli]));
        K[celli] += epsMuEff[celli]*A/(d*V[celli]);
    };

    for (const label facei : blocked_)
    {
        add(mesh_.faceOwner()[facei], facei);
        add(mesh_.faceNeighbour()[facei], facei);
    }
    forAll(blockedPatch_, patchi)
    {
        const label start = mesh_.boundaryMesh()[patchi].start();
        for (const label i : blockedPatch_[patchi])
        {
            add(mesh_.faceOwner()[start + i], start + i);
        }
    }

    const dimensionedVector Ugate("Ugate", dimVelocity, velocity());
    return fvm::Sp(K, U) - K*Ugate;
}


void fluidGate::report() const
{
    if (!active_)
    {
        return;
    }
    // A processor face is counted on its owner side only
    label n = blocked_.size();
    forAll(blockedPatch_, patchi)
    {
        const polyPatch& pp = mesh_.boundaryMesh()[patchi];
        if (blockedPatch_[patchi].size())
        {
            if (refCast<const processorPolyPatch>(pp).owner())
            {
                n += blockedPatch_[patchi].size();
            }
        }
    }
    reduce(n, sumOp<label>());
    Info<< "Fluid gate: lower edge z = " << zBottom_ << " m (top " << zTop_
        << " m), " << n << " face(s) blocked" << endl;
}

} // End namespace Foam
