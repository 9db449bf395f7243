"""Errors that map to the CLI's exit codes (2: bad input or refused plan, 3: solver failure)."""


class SceneError(ValueError):
    """A scene that must not be launched; one line per problem, each naming its field."""

    exit_code = 2

    def __init__(self, problems: list[str]):
        self.problems = list(problems)
        super().__init__("\n".join(self.problems))


class RunError(RuntimeError):
    """An engine failed or diverged; the message says what happened and where the log is."""

    exit_code = 3
