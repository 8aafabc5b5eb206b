"""Studies: the papers' parameter studies and users' sweeps, on one machine or a dask cluster."""

from .run import StudyError, StudyFailed, StudyInterrupted, run_case, run_study
from .spec import Study, load_study, study_descriptions, study_names

__all__ = [
    "Study",
    "StudyError",
    "StudyFailed",
    "StudyInterrupted",
    "load_study",
    "run_case",
    "run_study",
    "study_descriptions",
    "study_names",
]
