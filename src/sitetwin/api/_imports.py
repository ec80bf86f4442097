"""Import FastAPI without its one known import-time warning.

fastapi 0.163 imports ``opentelemetry._logs``, which opentelemetry-api 1.46 deprecates with a
DeprecationWarning at import time; the pair is pinned together, nothing here can fix it, and
test runs treat warnings as errors. Only that message is silenced, and only for the import.
"""

from __future__ import annotations

import warnings

with warnings.catch_warnings():
    warnings.filterwarnings(
        "ignore",
        message=r"The opentelemetry\._logs module is deprecated",
        category=DeprecationWarning,
    )
    import fastapi  # noqa: F401
