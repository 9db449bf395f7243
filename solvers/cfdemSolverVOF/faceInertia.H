// The face form's old-time momentum (pEqn.H), once a step: each face's own
// flux of the last step, eps_f rho_f^o phi^o / (eps_f^o dt), in place of the
// cells' old velocity that H carries, interpolated to the face. Only old-time
// fields: the same for every outer iteration and corrector of the step.
tmp<surfaceScalarField> faceInertia;
if (faceDrag)
{
    faceInertia =
    (
        fvc::interpolate(rhoEps.oldTime())*phi.oldTime()
       /fvc::interpolate(voidfraction.oldTime())
      - (fvc::interpolate(rhoEps.oldTime()*U.oldTime()) & mesh.Sf())
    )/runTime.deltaT();
}
