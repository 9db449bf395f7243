// The fluid velocity the particles' drag sees in the face form (faceDrag,
// pEqn.H): each face's eps_f phi shared out to the cells so that sum Ksl U V
// over the cells is the drag the faces take from the fluid. It equals the
// flux's own cell velocity, reconstruct(phi)/eps, where eps is uniform. One
// definition for the pressure corrector and for a start from written fields,
// so that a resumed run hands its particles what the uninterrupted run did.
#ifndef seenVelocity_H
#define seenVelocity_H

#include "faceReconstruct.H"

inline Foam::tmp<Foam::volVectorField> seenVelocity
(
    const faceReconstruct& reconstruct,
    const Foam::surfaceScalarField& epsf,
    const Foam::surfaceScalarField& phi,
    const Foam::volScalarField& voidfraction
)
{
    return reconstruct(epsf*phi)/Foam::sqr(voidfraction);
}

#endif
