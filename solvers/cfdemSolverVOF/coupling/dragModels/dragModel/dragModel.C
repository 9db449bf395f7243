#include "dragModel.H"
#include "error.H"

namespace Foam
{

defineTypeNameAndDebug(dragModel, 0);
defineRunTimeSelectionTable(dragModel, dictionary);


autoPtr<dragModel> dragModel::New(const dictionary& dict)
{
    const word model(dict.getOrDefault<word>("dragModel", "DiFelice"));
    auto cstrIter = dictionaryConstructorTablePtr_->cfind(model);
    if (!cstrIter.found())
    {
        FatalIOErrorInLookup
        (
            dict, "dragModel", model, *dictionaryConstructorTablePtr_
        ) << exit(FatalIOError);
    }
    return autoPtr<dragModel>(cstrIter()(dict));
}

} // End namespace Foam
