#!/usr/bin/python3
"""Writes the fuzz harnesses' seed corpora: tests/fuzz/corpus/<harness>/<seed>.

Small valid (and a few nearly valid) inputs of each format with small dims, the variants the
readers handle: NRRD raw/gzip/bzip2/ascii/hex encodings, byte and line skips, detached data;
NIfTI-1 plain and .nii.gz, swapped byte order, scaling; MetaImage attached (ElementDataFile =
LOCAL) and detached, zlib-compressed, HeaderSize; VolPack .den in both byte orders; raw with
its layout prefix (tests/fuzz/fuzz_raw.cpp); transfer-function JSON; fsw command lines.
None is over 64 KiB. Deterministic: running it again rewrites the same files.

    /usr/bin/python3 tests/fuzz/make_corpus.py [OUT_DIR]   (default: tests/fuzz/corpus)
"""
import bz2
import gzip
import os
import shutil
import struct
import sys
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
MAX_SEED = 64 * 1024


def samples(n, size=1, seed=7):
    """n samples of `size` bytes each, a deterministic pattern (not all equal)."""
    out = bytearray()
    v = seed
    for i in range(n * size):
        v = (v * 1103515245 + 12345) & 0x7FFFFFFF
        out.append((v >> 16) & 0xFF)
    return bytes(out)


def floats(n, big=False):
    return struct.pack((">" if big else "<") + "%df" % n, *[0.25 * (i % 9) - 1.0 for i in range(n)])


def gz(b):
    # mtime 0: the same bytes on every run
    return gzip.compress(b, compresslevel=6, mtime=0)


# ---- raw: 22-byte layout prefix (fuzz_raw.cpp) + the file ----
def raw_layout(dims, type_index, big=False, header=0, spacing=(1.0, 1.0, 1.0), shift=False):
    flags = (1 if big else 0) | (2 if shift else 0)
    return struct.pack("<3hBBH3f", *dims, type_index, flags, header, *spacing)


def raw_seeds():
    n = 4 * 3 * 2
    yield "uint8", raw_layout((4, 3, 2), 0) + samples(n)
    yield "uint16_big", raw_layout((4, 3, 2), 1, big=True) + samples(n, 2)
    yield "int16_header", raw_layout((4, 3, 2), 2, header=16) + b"H" * 16 + samples(n, 2)
    yield "float32_spacing", raw_layout((4, 3, 2), 3, spacing=(1.0, 0.5, 2.0)) + floats(n)
    yield "float32_nan", raw_layout((2, 2, 2), 3) + floats(7) + struct.pack("<f", float("nan"))
    yield "short_file", raw_layout((8, 8, 8), 0) + samples(100)
    yield "bad_dims", raw_layout((0, -3, 2), 0) + samples(8)
    yield "bad_spacing", raw_layout((2, 2, 2), 0, spacing=(1.0, float("inf"), -1.0)) + samples(8)
    yield "huge_header", raw_layout((2, 2, 2), 0, header=1, shift=True) + samples(8)


# ---- NRRD ----
NRRD_TYPES = {"uchar": 1, "signed char": 1, "ushort": 2, "short": 2, "float": 4, "double": 8}


def nrrd_header(type_, dims, encoding="raw", endian=None, extra=(), magic="NRRD0004"):
    lines = [magic, "# fsw fuzz seed", "type: " + type_, "dimension: 3",
             "sizes: %d %d %d" % dims, "encoding: " + encoding]
    if endian:
        lines.append("endian: " + endian)
    lines.extend(extra)
    return ("\n".join(lines) + "\n").encode()


def nrrd_data(type_, n, encoding, big=False):
    size = NRRD_TYPES[type_]
    if type_ in ("float", "double"):
        vals = [0.25 * (i % 9) - 1.0 for i in range(n)]
        fmt = "f" if type_ == "float" else "d"
        raw = struct.pack((">" if big else "<") + "%d%s" % (n, fmt), *vals)
        text = " ".join(repr(v) for v in vals)
    else:
        raw = samples(n, size)
        text = " ".join(str(b % 100) for b in samples(n))
    if encoding == "raw":
        return raw
    if encoding == "gzip":
        return gz(raw)
    if encoding == "bzip2":
        return bz2.compress(raw)
    if encoding == "ascii":
        return (text + "\n").encode()
    if encoding == "hex":
        return (raw.hex() + "\n").encode()
    raise ValueError(encoding)


def nrrd_seeds():
    d = (4, 3, 2)
    n = 24
    for enc in ("raw", "gzip", "bzip2", "ascii", "hex"):
        yield "uchar_" + enc, nrrd_header("uchar", d, enc) + b"\n" + nrrd_data("uchar", n, enc)
    yield "ushort_big", nrrd_header("ushort", d, "raw", "big") + b"\n" + nrrd_data("ushort", n, "raw")
    yield "short_gzip", (nrrd_header("short", d, "gzip", "little") + b"\n" +
                         nrrd_data("short", n, "gzip"))
    yield "float_spacings", (nrrd_header("float", d, "raw", "little",
                                         ["spacings: 1 0.5 2", "kinds: domain domain domain"]) +
                             b"\n" + nrrd_data("float", n, "raw"))
    yield "double_space", (nrrd_header("double", d, "raw", "little",
                                       ["space: right-anterior-superior",
                                        "space directions: (1,0,0) (0,2,0) (0,0,0.5)",
                                        "space origin: (0,0,0)"]) +
                           b"\n" + nrrd_data("double", n, "raw"))
    yield "signed_char_ascii", (nrrd_header("signed char", d, "ascii") + b"\n" +
                                nrrd_data("signed char", n, "ascii"))
    yield "byte_skip", (nrrd_header("uchar", d, "raw", extra=["byte skip: 5"]) + b"\n" + b"SKIP!" +
                        nrrd_data("uchar", n, "raw"))
    yield "line_skip_keyvalue", (nrrd_header("uchar", d, "raw", extra=["line skip: 1", "note:=x"],
                                             magic="NRRD0001") + b"\n" + b"skipped line\n" +
                                 nrrd_data("uchar", n, "raw"))
    yield "truncated_gzip", (nrrd_header("uchar", (16, 16, 16), "gzip") + b"\n" +
                             nrrd_data("uchar", 4096, "gzip")[:40])
    yield "dims_mismatch", nrrd_header("uchar", (5, 5, 5), "raw") + b"\n" + nrrd_data("uchar", n, "raw")


def nrrd_detached_seeds():
    d = (4, 3, 2)
    n = 24
    for enc in ("raw", "gzip", "ascii", "hex", "bzip2"):
        yield "uchar_" + enc, (nrrd_header("uchar", d, enc, extra=["data file: data.raw"]) +
                               b"\0" + nrrd_data("uchar", n, enc))
    yield "ushort_big_skip", (nrrd_header("ushort", d, "raw", "big",
                                          ["data file: ./data.raw", "byte skip: 3"]) + b"\0" +
                              b"abc" + nrrd_data("ushort", n, "raw", big=True))
    yield "float_list", (nrrd_header("float", d, "raw", "little", ["data file: LIST 3", "data.raw"]) +
                         b"\0" + nrrd_data("float", n, "raw"))
    yield "missing_data_file", nrrd_header("uchar", d, "raw", extra=["data file: absent.raw"]) + b"\0"
    yield "short_data", (nrrd_header("short", d, "raw", "little", ["data file: data.raw"]) + b"\0" +
                         samples(10))


# ---- NIfTI-1 ----
DT = {"uint8": (2, 1, "B"), "int16": (4, 2, "h"), "float32": (16, 4, "f"), "uint16": (512, 2, "H")}


def nifti(dtype, dims, big=False, pixdim=(1.0, 1.0, 1.0), slope=0.0, inter=0.0, ndim=3,
          vox_offset=352.0, data=None):
    code, size, fmt = DT[dtype]
    e = ">" if big else "<"
    h = bytearray(348)
    struct.pack_into(e + "i", h, 0, 348)
    dim = [ndim, *dims] + [1] * (7 - len(dims))
    struct.pack_into(e + "8h", h, 40, *dim)
    struct.pack_into(e + "hh", h, 70, code, size * 8)
    struct.pack_into(e + "8f", h, 76, 1.0, *pixdim, 1.0, 1.0, 1.0, 1.0)
    struct.pack_into(e + "f", h, 108, vox_offset)
    struct.pack_into(e + "ff", h, 112, slope, inter)
    h[123] = 10  # xyzt_units: mm, s
    h[344:348] = b"n+1\0"
    n = dims[0] * dims[1] * dims[2]
    if data is None:
        if dtype == "float32":
            data = floats(n, big)
        else:
            data = samples(n, size)
    pad = b"\0" * (int(vox_offset) - 348) if vox_offset >= 348 else b""
    return bytes(h) + pad + data


def nifti_seeds():
    d = (4, 3, 2)
    yield "uint8", nifti("uint8", d)
    yield "int16_big", nifti("int16", d, big=True, pixdim=(0.5, 0.5, 2.0))
    yield "float32", nifti("float32", d)
    yield "uint16_scaled", nifti("uint16", d, slope=2.0, inter=-10.0)
    yield "uint8_4d_one_frame", nifti("uint8", (4, 3, 2, 1), ndim=4)
    yield "offset_400", nifti("uint8", d, vox_offset=400.0)
    yield "truncated", nifti("uint8", d)[:360]
    yield "time_series", nifti("uint8", (2, 2, 2, 3), ndim=4, data=samples(24))


def nifti_gz_seeds():
    # Uncompressed inputs (the harness gzips them) and a few gzip streams as they are.
    for name, b in nifti_seeds():
        yield name, b
    d = (4, 3, 2)
    yield "gz_uint8", gz(nifti("uint8", d))
    yield "gz_float32_big", gz(nifti("float32", d, big=True))
    yield "gz_truncated", gz(nifti("uint8", (16, 16, 16)))[:120]


# ---- MetaImage ----
MET = {"MET_UCHAR": 1, "MET_USHORT": 2, "MET_SHORT": 2, "MET_FLOAT": 4}


def mha_header(etype, dims, datafile="LOCAL", extra=()):
    lines = ["ObjectType = Image", "NDims = 3", "DimSize = %d %d %d" % dims,
             "ElementType = " + etype]
    lines.extend(extra)
    lines.append("ElementDataFile = " + datafile)
    return ("\n".join(lines) + "\n").encode()


def met_data(etype, n, big=False):
    if etype == "MET_FLOAT":
        return floats(n, big)
    return samples(n, MET[etype])


def metaimage_seeds():
    d = (4, 3, 2)
    n = 24
    yield "uchar", mha_header("MET_UCHAR", d) + met_data("MET_UCHAR", n)
    yield "ushort_msb", (mha_header("MET_USHORT", d, extra=["BinaryData = True",
                                                           "BinaryDataByteOrderMSB = True"]) +
                         met_data("MET_USHORT", n))
    yield "short_spacing", (mha_header("MET_SHORT", d, extra=["ElementSpacing = 0.5 1 2",
                                                             "Offset = 0 0 0",
                                                             "ElementNumberOfChannels = 1"]) +
                            met_data("MET_SHORT", n))
    yield "float_header_size", (mha_header("MET_FLOAT", d, extra=["HeaderSize = 8"]) + b"8 bytes!" +
                                met_data("MET_FLOAT", n))
    yield "uchar_header_size_minus1", (mha_header("MET_UCHAR", d, extra=["HeaderSize = -1"]) +
                                       b"junk" + met_data("MET_UCHAR", n))
    z = zlib.compress(met_data("MET_USHORT", n))
    yield "compressed", (mha_header("MET_USHORT", d, extra=["CompressedData = True"]) + z)
    yield "compressed_size", (mha_header("MET_USHORT", d, extra=[
        "CompressedData = True", "CompressedDataSize = %d" % len(z)]) + z)
    yield "compressed_gzip", (mha_header("MET_UCHAR", d, extra=["CompressedData = True"]) +
                              gz(met_data("MET_UCHAR", n)))
    yield "truncated", mha_header("MET_UCHAR", (8, 8, 8)) + met_data("MET_UCHAR", n)


def metaimage_detached_seeds():
    d = (4, 3, 2)
    n = 24
    yield "uchar", mha_header("MET_UCHAR", d, "data.raw") + b"\0" + met_data("MET_UCHAR", n)
    yield "float_msb", (mha_header("MET_FLOAT", d, "data.raw", ["ElementByteOrderMSB = True"]) +
                        b"\0" + met_data("MET_FLOAT", n, big=True))
    yield "short_header_size", (mha_header("MET_SHORT", d, "data.raw", ["HeaderSize = 4"]) + b"\0" +
                                b"abcd" + met_data("MET_SHORT", n))
    yield "compressed", (mha_header("MET_UCHAR", d, "data.raw", ["CompressedData = True"]) + b"\0" +
                         zlib.compress(met_data("MET_UCHAR", n)))
    yield "missing_file", mha_header("MET_UCHAR", d, "absent.raw") + b"\0"


# ---- VolPack .den ----
def den(dims, big=False, map_length=None):
    e = ">" if big else "<"
    shorts = [1] + [0] * 24 + list(dims) + [0]  # map_version, 8 triples before map_len, warps
    shorts[1 + 3 * 2: 1 + 3 * 3] = list(dims)    # orig_len
    n = dims[0] * dims[1] * dims[2]
    h = struct.pack(e + "29h", *shorts) + struct.pack(e + "i", n if map_length is None else map_length)
    assert len(h) == 62, len(h)
    return h + samples(n)


def den_seeds():
    yield "little", den((4, 3, 2))
    yield "big", den((4, 3, 2), big=True)
    yield "bad_map_length", den((4, 3, 2), map_length=7)
    yield "truncated", den((8, 8, 8))[:100]


# ---- transfer-function JSON ----
def tf_json_seeds():
    yield "readme", b"""{
  "units": "normalized",
  "points": [
    {"x": 0.0,  "rgb": [0.0, 0.0, 0.0], "alpha": 0.0},
    {"x": 0.3,  "rgb": [1.0, 0.5, 0.2], "alpha": 0.05},
    {"x": 0.65, "rgb": [1.0, 1.0, 1.0], "alpha": 0.9}
  ]
}
"""
    yield "preset", b'{"preset": "ct-bone", "name": "bone", "comment": "x"}'
    yield "data_units", (b'{"units": "data", "description": "CT", "points": ['
                         b'{"x": -1000, "rgb": [0, 0, 0], "alpha": 0},'
                         b'{"x": 300, "rgb": [1, 0.9, 0.8], "alpha": 0.5, "comment": "bone"},'
                         b'{"x": 3000, "rgb": [1, 1, 1], "alpha": 1}]}')
    yield "range", (b'{"range": [0, 255], "points": [{"x": 0, "rgb": [0, 0, 0], "alpha": 0},'
                    b'{"x": 128, "rgb": [1, 0, 0], "alpha": 0.2}, {"x": 128, "rgb": [0, 1, 0], '
                    b'"alpha": 0.7}]}')
    yield "one_point", b'{"points": [{"x": 0.5, "rgb": [0.1, 0.2, 0.3], "alpha": 1e-3}]}'
    yield "bad_alpha", b'{"points": [{"x": 0.5, "rgb": [0, 0, 0], "alpha": 1.5}]}'
    yield "big_number", b'{"points": [{"x": 1e400, "rgb": [0, 0, 0], "alpha": 0}]}'


# ---- fsw command lines (one argument per line) ----
def cli_seeds():
    lines = {
        "render_default": ["render", "-o", "out.png"],
        "render_classic": ["render", "--method", "classic", "--size", "64x48", "--azimuth", "45",
                           "--elevation", "-10", "--roll", "5", "--magnify", "1.5", "--shading",
                           "--warp", "bilinear", "--ert", "0.95", "--threads", "2", "-q"],
        "render_fourier": ["render", "--method", "fourier", "--step", "0.5", "--zoom", "2",
                           "--window", "hann", "--border", "2", "--precision", "double",
                           "--classify", "preintegrated", "--tf", "ct-bone", "--size", "32x32"],
        "render_spatial": ["render", "--method", "spatial", "--filter", "do-c3-4ef", "--step", "1",
                           "--size", "16x16", "--background", "none"],
        "render_preintegrated": ["render", "--method", "preintegrated", "--lookup", "bilinear",
                                 "--buffer", "image", "--opacity-correction", "off",
                                 "--table-size", "64", "--iso", "0.5", "--no-skip",
                                 "--background", "0.1,0.2,0.3"],
        "render_raw": ["render", "vol.raw", "--dims", "4", "3", "2", "--type", "uint16",
                       "--endian", "big", "--spacing", "1", "1", "2", "--header-bytes", "8",
                       "-o", "x.exr"],
        "render_opencl": ["render", "--backend", "opencl", "--device", "0", "--size", "8x8"],
        "render_big": ["render", "--size", "16384x16384", "--magnify", "1000"],
        "render_bad": ["render", "--azimuth", "nan", "--threads", "100000", "--size", "0x5"],
        "info": ["info", "volume.nrrd"],
        "devices": ["devices"],
        "help": ["render", "--help"],
    }
    for name, args in lines.items():
        yield name, "\n".join(args).encode()
    yield "render_nul_separated", b"render\0--method\0classic\0--size\x0064x64"


HARNESSES = {
    "raw": raw_seeds, "nrrd": nrrd_seeds, "nrrd_detached": nrrd_detached_seeds,
    "nifti": nifti_seeds, "nifti_gz": nifti_gz_seeds, "metaimage": metaimage_seeds,
    "metaimage_detached": metaimage_detached_seeds, "den": den_seeds, "tf_json": tf_json_seeds,
    "cli_options": cli_seeds,
}


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "corpus")
    total = 0
    for harness, seeds in HARNESSES.items():
        d = os.path.join(out, harness)
        if os.path.isdir(d):
            shutil.rmtree(d)
        os.makedirs(d)
        for name, data in seeds():
            assert len(data) <= MAX_SEED, (harness, name, len(data))
            with open(os.path.join(d, name), "wb") as f:
                f.write(data)
            total += 1
    print("make_corpus: %d seeds for %d harnesses in %s" % (total, len(HARNESSES), out))


if __name__ == "__main__":
    main()
