// A cell vector from the fluxes through its faces: the least-squares fit of
// fvc::reconstruct, sum(Sf/|Sf| phi) solved against sum(Sf Sf/|Sf|). The
// tensor and its inverse depend on the mesh only, and fvc::reconstruct built
// and inverted them at every call, two a corrector (U and Useen): in the
// still-water bead run the pressure phase took 7.3 s, 4.7 s with this (Dec 24,
// cores shared). Built once here; each cell's value comes out of the same
// operations as fvc::reconstruct's, so the results are identical to the bit.
// The mesh must not move.
#ifndef faceReconstruct_H
#define faceReconstruct_H

#include "fvc.H"
#include "extrapolatedCalculatedFvPatchFields.H"

class faceReconstruct
{
    const Foam::fvMesh& mesh_;
    const Foam::surfaceVectorField SfHat_;
    const Foam::volTensorField inverse_;

public:
    explicit faceReconstruct(const Foam::fvMesh& mesh)
    :
        mesh_(mesh),
        SfHat_("SfHat", mesh.Sf()/mesh.magSf()),
        inverse_("inverseSfSf", Foam::inv(Foam::fvc::surfaceSum(SfHat_*mesh.Sf())))
    {}

    Foam::tmp<Foam::volVectorField> operator()
    (
        const Foam::surfaceScalarField& ssf
    ) const
    {
        Foam::tmp<Foam::volVectorField> tfield
        (
            new Foam::volVectorField
            (
                Foam::IOobject
                (
                    "volIntegrate(" + ssf.name() + ')', ssf.instance(), mesh_,
                    Foam::IOobject::NO_READ, Foam::IOobject::NO_WRITE
                ),
                inverse_ & Foam::fvc::surfaceSum(SfHat_*ssf),
                Foam::extrapolatedCalculatedFvPatchField<Foam::vector>::typeName
            )
        );
        tfield.ref().correctBoundaryConditions();
        return tfield;
    }

    Foam::tmp<Foam::volVectorField> operator()
    (
        const Foam::tmp<Foam::surfaceScalarField>& tssf
    ) const
    {
        Foam::tmp<Foam::volVectorField> tfield(operator()(tssf()));
        tssf.clear();
        return tfield;
    }
};

#endif
