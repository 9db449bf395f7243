/*---------------------------------------------------------------------------*\
    cfdemSolverVOF - drag laws, written as F = beta (U_f - U_p).

    beta is what goes implicitly into the fluid momentum equation
    (Ksl = sum beta / V_cell), so both sides see the same number.

    Chosen at run time (couplingProperties: dragModel <name>;), one folder each
    beside this one:
    DiFelice (default): Cd = (0.63 + 4.8/sqrt(Re))^2, Re = eps rho d |Ur|/mu,
        chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2/2),
        F = Cd rho pi d^2/8 |Ur| Ur eps^(2 - chi)
        (Di Felice 1994 with the superficial slip eps Ur; eps = 1 gives the
        single-sphere Dallavalle law)
    SchillerNaumann: Cd = 24/Re (1 + 0.15 Re^0.687), 0.44 above Re = 1000,
        Re = rho d |Ur|/mu; single-sphere law, no void-fraction correction
    Gidaspow: Ergun below eps = 0.8,
        K = 150 (1-eps)^2 mu/(eps d^2) + 1.75 (1-eps) rho |Ur|/d,
        Wen & Yu above, K = 3/4 Cd eps (1-eps) rho |Ur|/d eps^-2.65 with
        Cd = 24/(eps Re)(1 + 0.15 (eps Re)^0.687); beta = K Vp/(1 - eps)
        (Gidaspow 1994; jumps at eps = 0.8, as published)
\*---------------------------------------------------------------------------*/

#ifndef dragModel_H
#define dragModel_H

#include "dictionary.H"
#include "autoPtr.H"
#include "runTimeSelectionTables.H"

namespace Foam
{

class dragModel
{
public:

    TypeName("dragModel");

    declareRunTimeSelectionTable
    (
        autoPtr,
        dragModel,
        dictionary,
        (const dictionary& dict),
        (dict)
    );

    virtual ~dragModel() = default;

    //- Select by name (dragModel <name>; default DiFelice)
    static autoPtr<dragModel> New(const dictionary& dict);

    word name() const { return type(); }

    //- Drag coefficient beta [kg/s] for a sphere of diameter d in a fluid
    //  of density rho, viscosity mu, void fraction eps, slip speed magUr
    virtual scalar beta
    (
        scalar d, scalar rho, scalar mu, scalar eps, scalar magUr
    ) const = 0;
};

} // End namespace Foam

#endif
