// Water volume sum(eps alpha1 V), the quantity the eps*alpha1 transport
// conserves in a closed domain; 15 digits, so a 1e-6 change can be read.
{
    char waterVolumeText[32];
    std::snprintf
    (
        waterVolumeText, sizeof(waterVolumeText), "%.15e",
        gSum(mesh.V().field()*voidfraction.primitiveField()*alpha1.primitiveField())
    );
    Info<< "Water volume sum(eps alpha1 V) = " << waterVolumeText << endl;
}
