from os import PathLike
from typing import Any, Optional, Union

import numpy as np

class SweepResult(dict[str, np.ndarray]):
    """A sweep's summary: numpy arrays by column (the columns of ``vdyn sweep``'s CSV)."""

    columns: list[str]
    units: dict[str, Optional[str]]
    planned: int
    total: int
    failed: int
    threads: int
    @property
    def runs(self) -> int:
        """The number of rows."""
    def to_pandas(self) -> Any:
        """The summary as a ``pandas.DataFrame`` (needs pandas)."""
    def to_csv(self, path: Optional[Union[str, PathLike[str]]] = None) -> Optional[str]:
        """``vdyn sweep``'s summary CSV: the text, or written to ``path``."""
