"""Reading the sea's data files (RAO tables, measured records, spectrum tables): a file that is not
UTF-8 text, or not a NetCDF file, is refused with a ValueError naming the file and where it goes wrong,
never a decoder's or HDF5's own message alone."""

from __future__ import annotations

import io
from pathlib import Path


def utf8_text(path) -> io.StringIO:
    """The text of ``path`` as a file object (newline="" for csv); ValueError when it is not UTF-8, naming
    the line and the byte (a record saved as Latin-1 or UTF-16 by a spreadsheet)."""
    data = Path(path).read_bytes()
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise ValueError(
            f"{path}: not a UTF-8 text file (line {line}: byte 0x{data[exc.start]:02x} at offset {exc.start}, "
            f"{exc.reason}); the rule is a UTF-8 text file (save it as UTF-8, e.g. CSV UTF-8)"
        ) from None
    return io.StringIO(text.removeprefix("\ufeff"), newline="")


def load_netcdf(path, what: str):
    """The Dataset of a NetCDF file, loaded and closed; ValueError naming the file when it cannot be read.
    ``what``: the rule, the kind of file expected (e.g. "a RAO NetCDF file as RAO.to_netcdf writes it")."""
    import xarray as xr

    try:
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            return ds.load()
    except (OSError, ValueError, KeyError, TypeError) as exc:  # h5py's OSError for a damaged or foreign file
        reason = " ".join(str(exc).split()) or type(exc).__name__
        raise ValueError(f"{path}: cannot be read as NetCDF ({reason}); the rule is {what}") from None
