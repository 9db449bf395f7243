/*---------------------------------------------------------------------------*\
    cfdemSolverVOF - the gate in the fluid: a thin impermeable plate on the
    mesh faces of a plane x = const, lifted at a constant speed (the DEM
    gate of the granular collapse and slide scenes, seen by the fluid).

    Why a face baffle and not a Brinkman penalty: the plate sits on mesh
    faces with zero thickness, and its faces get exactly zero flux (the
    pressure coefficient Dp and phiHbyA are zeroed there), so no water, air
    or alpha crosses it. A penalty term in a cell zone leaks: the pressure
    equation interpolates 1/A linearly to the faces, so the face between a
    penalised cell and a free one keeps about half the free coefficient,
    and the zone only seals when it is several cells thick (here several
    2.5 mm cells, thicker than the real gate).

    The plate also drags the fluid next to it: each cell beside a blocked
    face gets the wall shear eps muEff |Sf| / d (U_gate - U) / V, implicit
    (d: cell centre to face); the viscous coupling through the face is cut.

    The interface normal and curvature treat the plate as a wall with a
    90 degree contact angle: the mixture's own see water on one side of the
    plate and air on the other as an interface, and surface tension drove
    currents of 0.5 m/s along a plate holding two water levels. The
    correction assumes a Gauss gradient for grad(nHat) (the templates') and
    a constant sigma.

    Its own dictionary, constant/fluidGateProperties (no file, or active
    false: no gate):
        active    true;
        x         0.0975;  // plane: faces with normal along x at this x
        zBottom   0;       // lower edge at startTime
        zTop      0.1;     // upper edge, fixed
        velocity  1.0;     // upward speed of the plate [m/s]
        startTime 0;       // the plate rests at zBottom until then
    A face is blocked while its centre z lies in (zBottom(t), zTop).
\*---------------------------------------------------------------------------*/

#ifndef fluidGate_H
#define fluidGate_H

#include "fvCFD.H"
#include "immiscibleIncompressibleTwoPhaseMixture.H"

namespace Foam
{

class fluidGate
{
    const fvMesh& mesh_;
    const immiscibleIncompressibleTwoPhaseMixture& mixture_;
    bool active_;
    scalar x_, zBottom0_, zTop_, speed_, startTime_;

    //- Faces in the plane: internal, and those of each processor patch
    labelList planeFaces_;
    List<labelList> planePatchFaces_;

    //- Whether the plane meets a processor boundary on any rank
    bool coupled_;

    //- Faces blocked at the current time (same layout)
    labelList blocked_;
    List<labelList> blockedPatch_;
    bool anyBlocked_;
    scalar zBottom_;

    //- Surface tension coefficient (constant)
    dimensionedScalar sigma_;

    //- Interface normal flux and surface tension force with the plate as a
    //  wall; empty while no face is blocked (the mixture's are used)
    autoPtr<surfaceScalarField> nHatf_;
    autoPtr<surfaceScalarField> stf_;

    //- Whether the plate covers a face in the plane now
    bool covered(const label facei) const
    {
        const scalar z = mesh_.faceCentres()[facei].z();
        return z > zBottom_ && z < zTop_;
    }

    //- Processor faces blocked, agreed with the neighbour; their number
    label blockCoupled();

public:

    fluidGate
    (
        const fvMesh& mesh,
        const immiscibleIncompressibleTwoPhaseMixture& mixture
    );

    bool active() const { return active_; }

    //- Lower edge and blocked faces at the current time (collective)
    void update();

    //- Velocity of the plate now
    vector velocity() const;

    //- Zero a face field on the blocked faces (both sides of a processor
    //  boundary agree on which)
    template<class Type>
    void block(GeometricField<Type, fvsPatchField, surfaceMesh>& f) const
    {
        for (const label facei : blocked_)
        {
            f[facei] = Zero;
        }
        auto& bf = f.boundaryFieldRef();
        forAll(blockedPatch_, patchi)
        {
            for (const label i : blockedPatch_[patchi])
            {
                bf[patchi][i] = Zero;
            }
        }
    }

    template<class Type>
    tmp<GeometricField<Type, fvsPatchField, surfaceMesh>> blocked
    (
        const tmp<GeometricField<Type, fvsPatchField, surfaceMesh>>& tf
    ) const
    {
        tmp<GeometricField<Type, fvsPatchField, surfaceMesh>> t
        (
            new GeometricField<Type, fvsPatchField, surfaceMesh>(tf)
        );
        block(t.ref());
        return t;
    }

    //- Interface normal and curvature near the plate; call after each
    //  mixture.correct() (collective)
    void correctInterface();

    //- Interface normal flux for the alpha compression
    const surfaceScalarField& nHatf() const
    {
        return nHatf_.valid() ? nHatf_() : mixture_.nHatf();
    }

    //- Surface tension force on the faces
    tmp<surfaceScalarField> surfaceTensionForce() const
    {
        if (stf_.valid())
        {
            return tmp<surfaceScalarField>(stf_());
        }
        return mixture_.surfaceTensionForce();
    }

    //- Implicit shear of the plate on the cells beside it, for UEqn
    tmp<fvVectorMatrix> shear
    (
        const volScalarField& epsMuEff,
        const volVectorField& U
    ) const;

    //- One log line: lower edge, number of blocked faces (collective)
    void report() const;
};

} // End namespace Foam

#endif
