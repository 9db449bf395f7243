/*---------------------------------------------------------------------------*\
    cfdemSolverVOF - drag law 'Gidaspow' (Gidaspow 1994): Ergun's packed-bed
    law below eps = 0.8, Wen & Yu's above; the dense-bed law that the
    fluidisation references (Ergun, Wen-Yu u_mf) are written in.
\*---------------------------------------------------------------------------*/

#ifndef GidaspowDrag_H
#define GidaspowDrag_H

#include "dragModel.H"

namespace Foam
{
namespace dragModels
{

class Gidaspow : public dragModel
{
public:

    TypeName("Gidaspow");

    explicit Gidaspow(const dictionary&) {}

    scalar beta(scalar, scalar, scalar, scalar, scalar) const override;
};

} // End namespace dragModels
} // End namespace Foam

#endif
