"""afsim.open of a damaged result file raises afsim.FileError, never crashes: a flipped size
in the HDF5 global heap (where variable-length strings live) is refused before HDF5 reads
it (afsim_h5_check_strings), as the library's own readers refuse it."""
import struct

import pytest

import afsim


def _heap_collections(data):
    """Offsets of the global heap collections ("GCOL" signatures) of an HDF5 file."""
    out, i = [], data.find(b"GCOL")
    while i >= 0:
        out.append(i)
        i = data.find(b"GCOL", i + 4)
    return out


def test_corrupt_heap_object_size(cli, tmp_path):
    path = tmp_path / "phase.h5"
    cli("phase", "--x", "R:0:4:5", "--y", "Pe:0:160:5", "-o", path)
    good = afsim.open(path)  # a result file (not a run): read by the module's own HDF5 walk
    assert good.attrs["afsim_version"]
    data = bytearray(path.read_bytes())
    cols = _heap_collections(data)
    assert cols, "no global heap collection in the phase file"
    # first object of the first collection: signature (4), version (1), reserved (3),
    # collection size (8); then index (2), reference count (2), reserved (4), object size (8)
    size_at = cols[0] + 16 + 8
    (size,) = struct.unpack_from("<Q", data, size_at)
    assert 0 < size < 1 << 20
    struct.pack_into("<Q", data, size_at, 1 << 40)
    bad = tmp_path / "bad.h5"
    bad.write_bytes(bytes(data))
    with pytest.raises(afsim.FileError, match="corrupt file"):
        afsim.open(bad)
