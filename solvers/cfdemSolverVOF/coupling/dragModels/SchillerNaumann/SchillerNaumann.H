/*---------------------------------------------------------------------------*\
    cfdemSolverVOF - drag law 'SchillerNaumann': Cd = 24/Re (1 + 0.15
    Re^0.687), 0.44 above Re = 1000; a single-sphere law, no void-fraction
    correction.
\*---------------------------------------------------------------------------*/

#ifndef SchillerNaumannDrag_H
#define SchillerNaumannDrag_H

#include "dragModel.H"

namespace Foam
{
namespace dragModels
{

class SchillerNaumann : public dragModel
{
public:

    TypeName("SchillerNaumann");

    explicit SchillerNaumann(const dictionary&) {}

    scalar beta(scalar, scalar, scalar, scalar, scalar) const override;
};

} // End namespace dragModels
} // End namespace Foam

#endif
