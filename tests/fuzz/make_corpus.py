#!/usr/bin/python3
"""Writes the fuzz harnesses' seed corpora: tests/fuzz/corpus/<harness>/<seed>.

Small valid (and a few nearly valid) inputs of each format with small dims, the variants the
readers handle: NRRD raw/gzip/bzip2/ascii/hex encodings, byte and line skips, detached data;
NIfTI-1 plain and .nii.gz, swapped byte order, scaling; MetaImage attached (ElementDataFile =
LOCAL) and detached, zlib-compressed, HeaderSize; VolPack .den in both byte orders; raw with
its layout prefix (tests/fuzz/fuzz_raw.cpp); DICOM files (explicit and implicit VR, big endian,
RLE, multi-frame, rescaled) and series of them (tests/fuzz/fuzz_dicom.cpp); multi-page TIFFs
(OpenImageIO's Python module); transfer-function JSON; fsw command lines; fsw view's client
messages.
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


# ---- DICOM (hand-written: no DICOM library in Python here) ----
TS_EXPLICIT_LE = "1.2.840.10008.1.2.1"
TS_IMPLICIT_LE = "1.2.840.10008.1.2"
TS_EXPLICIT_BE = "1.2.840.10008.1.2.2"
TS_RLE = "1.2.840.10008.1.2.5"
CT_IMAGE = "1.2.840.10008.5.1.4.1.1.2"
DICOM_SEPARATOR = b"\nFSW-SLICE\n"  # fuzz_dicom.cpp: between the files of a series
LONG_VR = {"OB", "OW", "OF", "SQ", "UT", "UN"}


def dcm_value(vr, v, big=False):
    e = ">" if big else "<"
    if isinstance(v, bytes):
        b = v
    elif vr == "US":
        vs = v if isinstance(v, (list, tuple)) else [v]
        b = struct.pack(e + "%dH" % len(vs), *vs)
    elif vr == "UL":
        b = struct.pack(e + "I", v)
    else:
        b = v.encode()
    if len(b) % 2:
        b += b"\0" if vr in ("UI", "OB") else b" "
    return b


def dcm_element(group, elem, vr, v, ts=TS_EXPLICIT_LE):
    big = ts == TS_EXPLICIT_BE and group != 2
    e = ">" if big else "<"
    b = dcm_value(vr, v, big)
    tag = struct.pack(e + "HH", group, elem)
    if ts == TS_IMPLICIT_LE and group != 2:
        return tag + struct.pack("<I", len(b)) + b
    if vr in LONG_VR:
        return tag + vr.encode() + b"\0\0" + struct.pack(e + "I", len(b)) + b
    return tag + vr.encode() + struct.pack(e + "H", len(b)) + b


def dcm_meta(ts, sop_uid):
    body = (dcm_element(2, 0x0001, "OB", b"\0\1") +
            dcm_element(2, 0x0002, "UI", CT_IMAGE) +
            dcm_element(2, 0x0003, "UI", sop_uid) +
            dcm_element(2, 0x0010, "UI", ts) +
            dcm_element(2, 0x0012, "UI", "1.2.826.0.1.3680043.9.7777.1"))
    return dcm_element(2, 0x0000, "UL", len(body)) + body


def packbits_rows(data, row):
    """RLE (PackBits) of `data`, each row of `row` bytes as literal runs."""
    out = bytearray()
    for r in range(0, len(data), row):
        chunk = data[r:r + row]
        for i in range(0, len(chunk), 128):
            lit = chunk[i:i + 128]
            out.append(len(lit) - 1)
            out += lit
    if len(out) % 2:
        out.append(0x80)  # a no-op byte pads the segment to an even length
    return bytes(out)


def rle_frame(pixels, cols, bytes_per_sample):
    """One frame of RLE Lossless: the 64-byte header, then a segment per byte of a sample
    (most significant first)."""
    n = len(pixels) // bytes_per_sample
    segments = []
    for k in reversed(range(bytes_per_sample)):  # little-endian samples: high byte first
        plane = bytes(pixels[i * bytes_per_sample + k] for i in range(n))
        segments.append(packbits_rows(plane, cols))
    offsets, at = [], 64
    for seg in segments:
        offsets.append(at)
        at += len(seg)
    header = struct.pack("<16I", len(segments), *(offsets + [0] * (15 - len(offsets))))
    return header + b"".join(segments)


def encapsulated(frames):
    item = lambda b: struct.pack("<HHI", 0xFFFE, 0xE000, len(b)) + b
    return (struct.pack("<HH", 0x7FE0, 0x0010) + b"OB\0\0" + struct.pack("<I", 0xFFFFFFFF) +
            item(b"") + b"".join(item(f) for f in frames) +
            struct.pack("<HHI", 0xFFFE, 0xE0DD, 0))


def dicom(rows=8, cols=8, bits=16, signed=False, frames=1, z=0.0, series="1.2.3.4.5.6.1",
          instance=1, slope=None, intercept=None, spacing_between=None, ts=TS_EXPLICIT_LE,
          pixels=None, photometric="MONOCHROME2", samples_per_pixel=1, preamble=True,
          orientation="1\\0\\0\\0\\1\\0", pixel_spacing="0.5\\0.5", position=None):
    bps = bits // 8
    n = rows * cols * frames
    if pixels is None:
        raw = samples(n, bps, seed=instance)
        if bps == 2:  # keep samples within BitsStored 12
            raw = b"".join(struct.pack("<H", (raw[2 * i] | raw[2 * i + 1] << 8) & 0x0FFF)
                           for i in range(n))
        pixels = raw
    sop = "1.2.3.4.5.6.1.%d" % instance
    el = lambda g, e, vr, v: dcm_element(g, e, vr, v, ts)
    ds = [el(8, 0x0016, "UI", CT_IMAGE), el(8, 0x0018, "UI", sop), el(8, 0x0060, "CS", "CT")]
    if spacing_between is not None:
        ds.append(el(0x18, 0x0050, "DS", "%g" % spacing_between))
        ds.append(el(0x18, 0x0088, "DS", "%g" % spacing_between))
    ds += [el(0x20, 0x000D, "UI", "1.2.3.4.5.6"), el(0x20, 0x000E, "UI", series),
           el(0x20, 0x0013, "IS", str(instance)),
           el(0x20, 0x0032, "DS", position or "-12.5\\40\\%g" % z),
           el(0x20, 0x0037, "DS", orientation),
           el(0x28, 0x0002, "US", samples_per_pixel), el(0x28, 0x0004, "CS", photometric)]
    if frames > 1:
        ds.append(el(0x28, 0x0008, "IS", str(frames)))
    ds += [el(0x28, 0x0010, "US", rows), el(0x28, 0x0011, "US", cols),
           el(0x28, 0x0030, "DS", pixel_spacing), el(0x28, 0x0100, "US", bits),
           el(0x28, 0x0101, "US", 12 if bits == 16 else 8),
           el(0x28, 0x0102, "US", 11 if bits == 16 else 7),
           el(0x28, 0x0103, "US", 1 if signed else 0)]
    if intercept is not None:
        ds.append(el(0x28, 0x1052, "DS", "%g" % intercept))
    if slope is not None:
        ds.append(el(0x28, 0x1053, "DS", "%g" % slope))
    if ts == TS_RLE:
        frame_bytes = rows * cols * bps
        ds.append(encapsulated([rle_frame(pixels[k * frame_bytes:(k + 1) * frame_bytes], cols, bps)
                                for k in range(frames)]))
    else:
        ds.append(el(0x7FE0, 0x0010, "OW" if bits == 16 else "OB", pixels))
    head = (b"\0" * 128 + b"DICM" + dcm_meta(ts, sop)) if preamble else b""
    return head + b"".join(ds)


def dicom_series(marker, files):
    return marker + DICOM_SEPARATOR.join(files)


def dicom_seeds():
    yield "uint16", dicom()
    yield "uint8", dicom(bits=8)
    yield "int16_rescale", dicom(signed=True, slope=2.0, intercept=-1024.0)
    yield "uint16_rescale_slope_only", dicom(slope=0.5)
    yield "multi_frame", dicom(frames=3, spacing_between=2.5)
    yield "multi_frame_int16", dicom(frames=2, signed=True, spacing_between=1.25, slope=1,
                                     intercept=-100)
    yield "rle_uint16", dicom(ts=TS_RLE)
    yield "rle_uint8_two_frames", dicom(ts=TS_RLE, bits=8, frames=2, spacing_between=1.0)
    yield "implicit_vr", dicom(ts=TS_IMPLICIT_LE)
    yield "explicit_big_endian", dicom(ts=TS_EXPLICIT_BE)
    yield "no_preamble", dicom(preamble=False, ts=TS_IMPLICIT_LE)
    yield "truncated_pixels", dicom()[:-40]
    yield "rgb_refused", dicom(bits=8, photometric="RGB", samples_per_pixel=3,
                               pixels=samples(8 * 8 * 3))
    yield "series_3_uint16", dicom_series(b"S", [dicom(z=1.5 * k, instance=k + 1)
                                                 for k in range(3)])
    yield "series_3_tilted", dicom_series(
        b"S", [dicom(position="%g\\%g\\0" % (0.6 * k, 0.8 * k), instance=k + 1,
                     orientation="0\\0\\1\\0.8\\-0.6\\0") for k in range(3)])
    yield "series_2_int16_rescale_file", dicom_series(
        b"F", [dicom(z=2.0 * k, instance=k + 1, signed=True, slope=1.0, intercept=-1024.0)
               for k in range(2)])
    yield "series_2_two_uids", dicom_series(
        b"S", [dicom(z=k, instance=k + 1, series="1.2.3.%d" % k) for k in range(2)])
    yield "series_3_uneven", dicom_series(b"S", [dicom(z=z, instance=k + 1)
                                                 for k, z in enumerate((0, 1, 3))])
    yield "series_2_duplicate", dicom_series(b"F", [dicom(z=0, instance=k + 1)
                                                    for k in range(2)])
    yield "series_2_mixed_sizes", dicom_series(
        b"S", [dicom(z=0, instance=1), dicom(rows=4, z=1, instance=2)])


# ---- TIFF stacks (OpenImageIO's Python module) ----
def tiff(pages, fmt="uint16", compression="none", tile=None, channels=1, size=8):
    import numpy
    import OpenImageIO as oiio
    import tempfile
    dtype = {"uint8": numpy.uint8, "uint16": numpy.uint16, "int16": numpy.int16,
             "float": numpy.float32, "double": numpy.float64}[fmt]
    specs = []
    for _ in range(pages):
        spec = oiio.ImageSpec(size, size, channels, fmt)
        spec.attribute("compression", compression)
        spec.attribute("Software", "fsw fuzz seed")
        spec.attribute("DateTime", "2024:01:01 00:00:00")
        if tile:
            spec.tile_width = spec.tile_height = tile
        specs.append(spec)
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "seed.tif")
        out = oiio.ImageOutput.create(path)
        assert out.open(path, specs), out.geterror()
        for k in range(pages):
            if k:
                assert out.open(path, specs[k], "AppendSubimage"), out.geterror()
            if fmt == "float" or fmt == "double":
                n = size * size * channels
                px = numpy.array([0.25 * ((i + k) % 9) - 1.0 for i in range(n)])
            else:
                px = numpy.frombuffer(samples(size * size * channels, seed=k + 1), numpy.uint8)
            assert out.write_image(px.astype(dtype).reshape(size, size, channels)), out.geterror()
        out.close()
        with open(path, "rb") as f:
            return f.read()


def tiff_seeds():
    yield "uint8_1", tiff(1, "uint8")
    yield "uint16_3", tiff(3, "uint16")
    yield "int16_2", tiff(2, "int16")
    yield "float_2", tiff(2, "float")
    yield "uint8_3_lzw", tiff(3, "uint8", "lzw")
    yield "uint16_2_zip", tiff(2, "uint16", "zip")
    yield "float_1_tiled_16x16", tiff(1, "float", tile=16, size=16)  # tiles: multiples of 16
    yield "uint8_2_packbits", tiff(2, "uint8", "packbits")
    yield "rgb_refused", tiff(1, "uint8", channels=3)
    yield "double_refused", tiff(1, "double")
    yield "truncated", tiff(3, "uint16")[:300]


# ---- fsw view's client messages (web/PROTOCOL.md) ----
def viewer_message_seeds():
    yield "view", b'{"type":"view","azimuth":-45.5,"elevation":10,"roll":5,"zoom":1.5,' \
                  b'"width":640,"height":480,"input":7}'
    yield "view_partial", b'{"type":"view","width":16,"height":4096}'
    yield "tf_points", (b'{"type":"tf","editing":true,"points":[{"x":0,"rgb":[0,0,0],"alpha":0},'
                        b'{"x":0.3,"rgb":[1,0.5,0.2],"alpha":0.05},'
                        b'{"x":1,"rgb":[1,1,1],"alpha":0.9}]}')
    yield "tf_preset", b'{"type":"tf","preset":"iso-peak","editing":false}'
    yield "settings", (b'{"type":"settings","fast":"preintegrated","quality":"spatial",'
                       b'"backend":"cpu","device":0,"step":0.25,"fourierZoom":2,"window":"hann",'
                       b'"classify":"preintegrated","shading":true,"refine":false}')
    yield "settings_opencl", (b'{"type":"settings","backend":"opencl","device":3,'
                              b'"quality":"fourier","window":"bartlett","fourierZoom":0}')
    yield "refine", b'{"type":"refine"}'
    yield "bad_field", b'{"type":"view","pan":1}'
    yield "bad_json", b'{"type":"view","azimuth":'
    yield "bad_value_text", ('{"type":"settings","window":"%s"}' % ("\u20ac" * 30)).encode()


def volume_box_seeds():
    """fuzz_volume_box: a format byte (0 NRRD, 1 NIfTI, 2 MetaImage), the box's corners as
    six bytes, then the file: the readers' seeds with boxes inside, across and past the dims."""
    boxes = [bytes([0, 0, 0, 255, 255, 255]), bytes([1, 0, 1, 3, 2, 2]), bytes([0, 2, 0, 9, 3, 1])]
    for fmt, seeds in ((0, nrrd_seeds), (1, nifti_seeds), (2, metaimage_seeds)):
        for n, (name, data) in enumerate(seeds()):
            yield "%d_%s" % (fmt, name), bytes([fmt]) + boxes[n % len(boxes)] + data


HARNESSES = {
    "raw": raw_seeds, "nrrd": nrrd_seeds, "nrrd_detached": nrrd_detached_seeds,
    "nifti": nifti_seeds, "nifti_gz": nifti_gz_seeds, "metaimage": metaimage_seeds,
    "metaimage_detached": metaimage_detached_seeds, "den": den_seeds, "dicom": dicom_seeds,
    "tiff": tiff_seeds, "tf_json": tf_json_seeds, "cli_options": cli_seeds,
    "viewer_message": viewer_message_seeds, "volume_box": volume_box_seeds,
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
