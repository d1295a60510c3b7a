#!/usr/bin/python3
"""feedcov: the work of `feedcov fit` in vectorised numpy/scipy, the reference of
tools/bench_fit.sh (issue 20). Not part of the product.

  fit_numpy.py generate N SEED OUT.csv   a sample: ln A ~ N(3.9, 0.6^2), ln(s-1) ~ N(-2.1, 0.62^2)
  fit_numpy.py fit IN.csv [--gof-resamples B] [--bootstrap B] [--seed S]

fit reads the table, fits lognormals to A and s - 1 (maximum likelihood, t and chi-square
intervals), computes the KS distance and the AD statistic against the fitted normal of the
logarithms with p-values from B parametric resamples (normal samples of the same size,
refitted: the statistics with estimated parameters do not depend on the true ones), the
Pearson and Spearman correlation of ln A and ln(s - 1), the empirical prediction
(omega_opt, rho_free_max, rho_stick_max of eqs. 20-30 summed over the particles, omega_opt
by Brent's method on the slope of rho_free), the independent and correlated lognormal
predictions (48 x 48 Gauss-Hermite nodes) and the percentile bootstrap intervals of the
empirical prediction over particle resamples, recorded at 25, 50, 100, ... resamples as
feedcov does. It prints the figures as JSON, to compare with feedcov's.
GPL-3.0-or-later.
"""
import json
import sys

import numpy as np
from scipy import optimize, special, stats


def generate(n, seed, path):
    r = np.random.default_rng(seed)
    a = np.exp(r.normal(3.9, 0.6, n))
    s = 1.0 + np.exp(r.normal(-2.1, 0.62, n))
    p = s * np.sqrt(4.0 * np.pi * a)
    np.savetxt(path, np.column_stack([a, p]), delimiter=",", header="area,hull_perimeter",
               comments="", fmt="%.17g")


def gof_stats(z):
    """KS and AD of sorted standardised values z (rows) against the standard normal."""
    n = z.shape[-1]
    lu = special.log_ndtr(z)
    l1u = special.log_ndtr(-z)
    u = np.exp(lu)
    i = np.arange(1, n + 1)
    ks = np.maximum((i / n - u).max(axis=-1), (u - (i - 1) / n).max(axis=-1))
    ad = -n - ((2 * i - 1) * (lu + l1u[..., ::-1])).sum(axis=-1) / n
    return ks, ad


def fit_logs(y, level, nres, rng):
    n = y.size
    mu, sd = y.mean(), y.std()
    ks, ad = gof_stats(np.sort((y - mu) / sd)[None, :])
    a = 1 - level
    s2 = sd * sd * n / (n - 1)
    h = stats.t.ppf(1 - a / 2, n - 1) * np.sqrt(s2 / n)
    sig_ci = np.sqrt((n - 1) * s2 / stats.chi2.ppf([1 - a / 2, a / 2], n - 1))
    ge_ks = ge_ad = 0
    chunk = max(1, min(nres, 2_000_000 // n))
    done = 0
    while done < nres:
        k = min(chunk, nres - done)
        zb = rng.standard_normal((k, n))
        zb.sort(axis=1)
        zb -= zb.mean(axis=1, keepdims=True)
        zb /= zb.std(axis=1, keepdims=True)
        kb, ab = gof_stats(zb)
        ge_ks += int((kb >= ks[0]).sum())
        ge_ad += int((ab >= ad[0]).sum())
        done += k
    return {"mu": mu, "sigma": sd, "mu_ci": [mu - h, mu + h], "sigma_ci": list(sig_ci),
            "ks": float(ks[0]), "ks_p": (1 + ge_ks) / (1 + nres), "ad": float(ad[0]),
            "ad_p": (1 + ge_ad) / (1 + nres)}


def predict(c, w):
    """omega_opt, rho_free_max, rho_stick_max of nodes c (eq. 20), area weights w (sum 1)."""
    def slope(om):
        e = w * np.exp(-om * c)
        return (e * (1.0 - om * c)).sum()
    lo, hi = 1.0 / (w * c).sum(), 1.0 / c.min()
    om = optimize.brentq(slope, lo, hi, xtol=1e-300, rtol=1e-13)
    return om, om * (w * np.exp(-om * c)).sum(), (w / c).sum()


def empirical(a, p, k=None):
    k = np.full(a.size, 1.0 / a.size) if k is None else k / k.sum()
    abar, pbar = (k * a).sum(), (k * p).sum()
    c = 1.0 + a / abar + p * pbar / (2 * np.pi * abar)  # eq. 20
    return predict(c, k * a / abar)


def lognormal(mu_a, sa, mu_s, ss, r, nodes=48):
    x, wt = np.polynomial.hermite.hermgauss(nodes)
    z1, z2 = np.meshgrid(np.sqrt(2) * x, np.sqrt(2) * x, indexing="ij")
    ww = np.outer(wt, wt).ravel() / np.pi
    a = np.exp(sa * z1.ravel())
    s = 1 + np.exp(mu_s + ss * (r * z1.ravel() + np.sqrt(1 - r * r) * z2.ravel()))
    return empirical(a, s * np.sqrt(4 * np.pi * a), ww)


def corr_p(r, df):
    t = abs(r) * np.sqrt(df / (1 - r * r))
    return 2 * stats.t.sf(t, df)


def fit(path, nres, boot, seed, level=0.95):
    rng = np.random.default_rng(seed)
    d = np.loadtxt(path, delimiter=",", skiprows=1, usecols=(0, 1))
    a, p = d[:, 0], d[:, 1]
    n = a.size
    sm1 = p / np.sqrt(4 * np.pi * a) - 1
    la, ls = np.log(a), np.log(sm1)
    out = {"n": n, "area": fit_logs(la, level, nres, rng), "shape": fit_logs(ls, level, nres, rng)}
    pr = np.corrcoef(la, ls)[0, 1]
    sr = stats.spearmanr(la, ls)[0]
    out["correlation"] = {"pearson": pr, "pearson_p": corr_p(pr, n - 2), "spearman": sr,
                          "spearman_p": corr_p(sr, n - 2)}
    fa, fs = out["area"], out["shape"]
    out["empirical"] = empirical(a, p)
    out["lognormal"] = lognormal(fa["mu"], fa["sigma"], fs["mu"], fs["sigma"], 0.0)
    out["correlated_lognormal"] = lognormal(fa["mu"], fa["sigma"], fs["mu"], fs["sigma"], pr)
    vals = np.empty((boot, 3))
    steps, nxt = [], 25
    for b in range(boot):
        idx = rng.integers(0, n, n)
        vals[b] = empirical(a[idx], p[idx])
        if b + 1 == nxt or b + 1 == boot:
            q = np.quantile(vals[:b + 1], [(1 - level) / 2, (1 + level) / 2], axis=0)
            steps.append({"resamples": b + 1, "ci": q.T.tolist()})
        if b + 1 == nxt:
            nxt *= 2
    out["bootstrap"] = {"resamples": boot, "steps": steps}
    return out


def main(argv):
    if len(argv) == 5 and argv[1] == "generate":
        generate(int(argv[2]), int(argv[3]), argv[4])
        return 0
    if len(argv) >= 3 and argv[1] == "fit":
        opt = {"--gof-resamples": 999, "--bootstrap": 200, "--seed": 1}
        rest = argv[3:]
        if len(rest) % 2 or any(k not in opt for k in rest[::2]):
            sys.exit(__doc__)
        for k, v in zip(rest[::2], rest[1::2]):
            opt[k] = int(v)
        res = fit(argv[2], opt["--gof-resamples"], opt["--bootstrap"], opt["--seed"])
        print(json.dumps(res, default=float, indent=1))
        return 0
    sys.exit(__doc__)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
