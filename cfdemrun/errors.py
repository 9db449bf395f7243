"""Errors that map to the CLI's exit codes (2: bad input or refused plan, 3: solver failure, 128 + N:
stopped by signal N)."""


class SceneError(ValueError):
    """A scene that must not be launched; one line per problem, each naming its field."""

    exit_code = 2

    def __init__(self, problems: list[str]):
        self.problems = list(problems)
        super().__init__("\n".join(self.problems))


class RunError(RuntimeError):
    """An engine failed or diverged; the message says what happened and where the log is."""

    exit_code = 3


class EngineKilled(RunError):
    """An engine ended by a signal from outside (kill, the kernel's out-of-memory killer) under a
    live cfdemrun: the other engines are stopped, nothing written is lost, --resume goes on."""


class Terminated(KeyboardInterrupt):
    """SIGTERM or SIGHUP (a kill, a batch system's time-out, a closed terminal): the run stops as
    Ctrl-C stops it (every engine stopped, status.json says interrupted, --resume continues), and
    the command exits 128 + the signal's number, as a shell reports a process that signal ended."""

    def __init__(self, signum: int = 15):
        super().__init__(signum)
        self.signum = signum

    @property
    def exit_code(self) -> int:
        return 128 + self.signum

    @property
    def signal_name(self) -> str:
        import signal

        return signal.Signals(self.signum).name


class TimeLimit(Terminated):
    """Slurm's warning that the job's time limit is near (the job script asks for SIGUSR1 ahead
    of it): the run stops as on SIGTERM, and its job chains the next segment, which goes on
    with --resume (cfdemrun.studies.batch)."""

    def __init__(self, signum: int = 10):
        super().__init__(signum)
