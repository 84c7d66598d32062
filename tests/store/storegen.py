"""Rail-stream blocks for the store tests, written by Python alone (repr()
gives the shortest round-trip form of a double), and an h5py walker that
follows the store's external links."""

import os

import h5py
import numpy as np


def block(table, record, meta, columns, units, data):
    lines = ["# rail-stream 1", "# table: " + table, "# record: " + record]
    for k, v in meta.items():
        lines.append("# %s: %s" % (k, v))
    lines.append("# columns: " + "\t".join(columns))
    lines.append("# units: " + "\t".join(units))
    data = np.asarray(data, dtype=float).reshape(-1, len(columns))
    for row in data:
        lines.append("\t".join(repr(float(x)) for x in row))
    return "\n".join(lines) + "\n"


PSD_UNITS = ["Hz", "m2 s-4 Hz-1", "m2 s-4 Hz-1", "m2 s-4 Hz-1"]


def psd_data(seed, n=1025):
    """A PSD that depends on seed only; awkward doubles included."""
    rng = np.random.default_rng(seed)
    f = np.arange(n) * (10000.0 / 2048.0)
    p = rng.lognormal(-10, 2, n)
    p[1] = 5e-324
    lo, hi = p * 0.25, p * 4.0
    hi[2] = np.nan
    return np.column_stack([f, p, lo, hi])


def psd_block(record, source, seed, n=1025, extra=None):
    meta = {"source": source, "channel": 1, "fs_hz": 10000,
            "n_samples": 300000, "start_s": 0, "end_s": 30,
            "unit": "m s-2", "scale": 1, "window": "hann", "nperseg": 2048,
            "noverlap": 1024, "nfft": 2048, "detrend": "constant",
            "scaling": "density", "average": "mean", "n_segments": 292,
            "enbw_hz": repr(7.32421875 * 1.0000000000001), "dof": 540.5,
            "confidence": 0.95, "speed": "60km/h",
            "speed_mps": repr(60 / 3.6)}
    if extra:
        meta.update(extra)
    return block("psd", record, meta, ["freq_hz", "psd", "psd_lo", "psd_hi"],
                 PSD_UNITS, psd_data(seed, n))


PEAK_COLS = ["freq_hz", "bin", "psd", "level_db", "prominence_db", "width_hz",
             "significant"]
PEAK_UNITS = ["Hz", "1", "m2 s-4 Hz-1", "dB", "dB", "Hz", "1"]


def peaks_block(record, source, seed):
    rng = np.random.default_rng(seed)
    n = 4
    d = np.column_stack([400 + 600 * rng.random(n), rng.integers(80, 200, n),
                         rng.random(n), rng.normal(-60, 5, n),
                         rng.random(n) * 10, rng.random(n) * 5,
                         [1, 0, np.nan, 1]])
    meta = {"source": source, "channel": 1, "fs_hz": 10000,
            "band_lo_hz": 400, "band_hi_hz": 1000, "min_prominence_db": 3,
            "df_hz": 4.8828125, "interpolation": "parabolic-db",
            "n_peaks": n}
    return block("peaks", record, meta, PEAK_COLS, PEAK_UNITS, d)


MATCH_COLS = ["freq_hz", "pred_hz", "delta_hz", "order", "spacing_m",
              "eta_r_mag", "amplification", "prominence_db", "wavelength_m"]
MATCH_UNITS = ["Hz", "Hz", "Hz", "1", "m", "1", "1", "dB", "m"]


def matches_block(record, source, seed):
    rng = np.random.default_rng(seed)
    d = rng.random((3, len(MATCH_COLS)))
    d[1, 1:3] = np.nan
    meta = {"source": source, "channel": 1, "speed_mps": repr(60 / 3.6),
            "tolerance": "max(2 bins, 3%)", "param_EI": 6420000,
            "param_s": repr(2e8 / 3), "param_fra_class": 6,
            "train": "train-metro3"}
    return block("matches", record, meta, MATCH_COLS, MATCH_UNITS, d)


def records(f):
    """Record names of an open store, following external links."""
    out = []

    def walk(g, prefix):
        for name in g:
            link = g.get(name, getlink=True)
            full = prefix + name
            if isinstance(link, h5py.ExternalLink):
                out.append(full)
            elif isinstance(g[name], h5py.Group):
                if "created" in g[name].attrs:
                    out.append(full)
                else:
                    walk(g[name], full + "/")
    if "records" in f:
        walk(f["records"], "")
    return sorted(out)


def all_objects(g):
    """Every group and dataset under g, through external links too."""
    out = [g]
    for name in g:
        o = g[name]
        if isinstance(o, h5py.Group):
            out.extend(all_objects(o))
        else:
            out.append(o)
    return out


def same_bits(a, b):
    a = np.ascontiguousarray(a, dtype=np.float64)
    b = np.ascontiguousarray(b, dtype=np.float64)
    return a.shape == b.shape and np.array_equal(a.view(np.uint64),
                                                 b.view(np.uint64))


def touch(path, content):
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    with open(path, "wb") as f:
        f.write(content)
