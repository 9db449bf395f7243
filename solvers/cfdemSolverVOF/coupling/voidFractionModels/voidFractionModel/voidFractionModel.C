#include "voidFractionModel.H"
#include "error.H"

#include <cmath>

namespace Foam
{

defineTypeNameAndDebug(voidFractionModel, 0);
defineRunTimeSelectionTable(voidFractionModel, dictionary);

voidFractionModel::voidFractionModel
(
    const fvMesh& mesh,
    const cellLocator& locator,
    const word& name,
    scalar maxRatio
)
:
    mesh_(mesh),
    locator_(locator),
    name_(name),
    maxRatio_(maxRatio)
{}


autoPtr<voidFractionModel> voidFractionModel::New
(
    const dictionary& dict,
    const fvMesh& mesh,
    const cellLocator& locator
)
{
    const word model(dict.get<word>("voidFractionModel"));
    auto cstrIter = dictionaryConstructorTablePtr_->cfind(model);
    if (!cstrIter.found())
    {
        FatalIOErrorInLookup
        (
            dict, "voidFractionModel", model, *dictionaryConstructorTablePtr_
        ) << exit(FatalIOError);
    }
    return autoPtr<voidFractionModel>
    (
        cstrIter()(mesh, locator, dict.optionalSubDict(model + "Coeffs"))
    );
}


void voidFractionModel::checkSize(scalar diameter, label centreCell) const
{
    if (centreCell < 0)
    {
        return;
    }
    const scalar dx = std::cbrt(mesh_.V()[centreCell]);
    if (diameter > maxRatio_*dx)
    {
        FatalErrorInFunction
            << "A particle of diameter " << diameter << " m sits in a cell of"
            << " size " << dx << " m (ratio " << diameter/dx << "). The '"
            << name_ << "' void fraction model is only valid up to a ratio of "
            << maxRatio_ << ": use a coarser mesh, or the 'divided' or"
            << " 'bigParticle' model, or raise maxDiameterToCellRatio in "
            << name_ << "Coeffs if you accept the error." << exit(FatalError);
    }
}

} // End namespace Foam
