/*---------------------------------------------------------------------------*\
    cfdemSolverVOF - drag law 'DiFelice' (Di Felice 1994): Cd = (0.63 +
    4.8/sqrt(Re))^2 with the void-fraction correction eps^(2 - chi); eps = 1
    gives the single-sphere Dallavalle law. The default.
\*---------------------------------------------------------------------------*/

#ifndef DiFeliceDrag_H
#define DiFeliceDrag_H

#include "dragModel.H"

namespace Foam
{
namespace dragModels
{

class DiFelice : public dragModel
{
public:

    TypeName("DiFelice");

    explicit DiFelice(const dictionary&) {}

    scalar beta(scalar, scalar, scalar, scalar, scalar) const override;
};

} // End namespace dragModels
} // End namespace Foam

#endif
