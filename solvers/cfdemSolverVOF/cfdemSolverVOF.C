/*---------------------------------------------------------------------------*\
Application
    cfdemSolverVOF

Description
    Unresolved CFD-DEM with a VOF free surface: two incompressible fluids
    (water, air) and DEM particles (LIGGGHTS as a library, same MPI job).

    Volume-averaged Navier-Stokes in the void fraction eps; the phase
    fraction alpha1 (water / fluid volume) is transported as eps*alpha1 with
    MULES; the pressure equation carries d(eps)/dt; particle drag enters the
    fluid momentum implicitly through Ksl. PIMPLE loop, fixed time step.
\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "CMULES.H"
#include "immiscibleIncompressibleTwoPhaseMixture.H"
#include "turbulentTransportModel.H"
#include "pimpleControl.H"

#include "particleCloud.H"
#include "phaseTimer.H"
#include "fluidGate.H"
#include "seenVelocity.H"

int main(int argc, char *argv[])
{
    argList::addNote
    (
        "Coupled CFD-DEM solver (LIGGGHTS) for particles in two immiscible"
        " incompressible fluids with a VOF interface"
    );

    #include "setRootCaseLists.H"
    #include "createTime.H"
    #include "createMesh.H"

    pimpleControl pimple(mesh);

    #include "createFields.H"

    turbulence->validate();

    // phaseTimerBarriers (controlDict, a diagnostic): a barrier before each
    // phase, so that on several ranks the waits are a phase of their own
    phaseTimer timer
    (
        runTime.globalPath(),
        runTime.controlDict().getOrDefault<bool>("phaseTimerBarriers", false)
    );
    particleCloud cloud(mesh, voidfraction, Ksl, KslUs, timer);
    cloud.checkTimeStep();
    cloud.initialise();
    fluidGate gate(mesh, mixture);
    rhoEps == rho*voidfraction;
    #include "waterVolume.H"

    Info<< "\nStarting time loop\n" << endl;

    while (runTime.run())
    {
        #include "CourantNo.H"

        ++runTime;

        Info<< "Time = " << runTime.timeName() << nl << endl;

        // The plate where it is at the end of this step; no flux through it
        // for the alpha solve either (phi is the last step's)
        gate.update();
        gate.block(phi);

        // Particles first: they see the fluid of the last step, the fluid
        // then sees the new void fraction and Ksl
        if (cloud.couplingDue())
        {
            cloud.evolve(faceDrag ? Useen : U, p, rho, mixture.mu()());
        }

        timer.start(phaseTimer::P);
        #include "faceInertia.H"
        timer.stop();

        while (pimple.loop())
        {
            timer.start(phaseTimer::ALPHA);
            if (freeSurface)
            {
                #include "alphaEqn.H"
                mixture.correct();
                gate.correctInterface();
                rho == alpha1*rho1 + alpha2*rho2;
            }
            else
            {
                // all water: alpha1 = 1, rho = rho1 (createFields.H)
                rhoPhi = phi*rho1;
                #include "waterVolume.H"
            }
            rhoEps == rho*voidfraction;
            timer.stop();

            timer.start(phaseTimer::U);
            #include "UEqn.H"
            timer.stop();

            timer.start(phaseTimer::P);
            #include "pCoeffs.H"
            while (pimple.correct())
            {
                #include "pEqn.H"
            }
            timer.stop();

            // Timed with the momentum: no phase of its own
            if (pimple.turbCorr())
            {
                timer.start(phaseTimer::U);
                turbulence->correct();
                timer.stop();
            }
        }

        // The DEM asked to end here (e.g. the grains are at rest), or this is
        // the last step: write this time, which the DEM's own final output
        // matches, and stop (OpenFOAM writes the end time only when it falls
        // on the write interval)
        const bool lastStep =
            runTime.value() > runTime.endTime().value() - 0.5*runTime.deltaTValue();
        if (cloud.stopRequested() || lastStep)
        {
            runTime.writeAndEnd();
        }
        else
        {
            runTime.write();
        }
        if (runTime.writeTime())
        {
            timer.write(runTime.value());
            gate.report();
            cloud.reportWork();
        }

        runTime.printExecutionTime(Info);
    }

    cloud.finish();
    timer.write(runTime.value());
    Info<< "Timing: " << timer.summary().c_str() << nl
        << "Timing over the ranks: " << timer.overRanks().c_str() << nl
        << "Memory: " << phaseTimer::peakMemory().c_str() << nl
        << "End\n" << endl;

    return 0;
}
