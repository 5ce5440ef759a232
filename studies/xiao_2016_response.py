"""Xiao et al. (2016) §6: dynamic response of the three-stage train (ring-gear vibration and its spectrum).

    python studies/xiao_2016_response.py --out DIR [--quick]

Input speed 565 rpm, output load 72 kN m (balanced input torque), trapezoidal mesh stiffness (contact ratios
1.5 / 1.63, eps = 0.1), static transmission error 10 um at every mesh, Rayleigh damping C = 5 M + 5e-5 K0.
Member speeds and mesh frequencies come from the Willis relation with fixed rings (stage-1 mesh 170.0 Hz, as in
the paper; 42.1 and 11.0 Hz for stages 2 and 3 from Table 1's tooth numbers; the paper reports 50 Hz for stage
2). Writes ``DIR/xiao_2016_response.csv`` (time histories of the three ring rotations ``u = r theta``, m) and
``DIR/xiao_2016_spectra.csv`` (``frequency [Hz]`` and the three amplitude spectra in m), and ``DIR/xiao_2016_response.png``.
Printed: peak-to-peak ring vibration and the main spectral peaks. Amplitudes are not comparable with Fig. 5
(masses and support data are assumed); the spectral content is: stage-1 rotational excitation appears only at
harmonics L with L Z_r / N integer (65 L / 3: L = 3, 6), the mesh-phasing rule at work. ``--quick``: 0.25 s
simulated instead of 1.5 s.
"""

from __future__ import annotations

import argparse
import tomllib
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from instab.gears.kinematics import rpm_to_rad_s, stage_speeds
from instab.gears.lumped.modelfile import load_model
from instab.gears.lumped.response import forced_response
from instab.io.csvfile import EPS_CONVENTION, column, write_csv

MODEL = Path(__file__).resolve().parents[1] / "instab" / "data" / "lumped" / "xiao_2016_three_stage.toml"
TEETH = ((25, 65), (21, 69), (24, 72))  # Table 1 (sun, ring)
RINGS = ("stage1.ring.u", "stage2.ring.u", "stage3.ring.u")


def mesh_frequencies(input_rpm: float) -> dict:
    """Mesh frequency of each stage (rad/s), fixed rings, sun of stage i+1 = carrier of stage i."""
    w, out = float(rpm_to_rad_s(input_rpm)), {}
    for i, (zs, zr) in enumerate(TEETH):
        sp = stage_speeds(zs, zr, sun=w, ring=0.0)
        out[f"stage{i + 1}"] = sp.mesh_frequency
        w = sp.carrier
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, type=Path)
    ap.add_argument("--quick", action="store_true", help="0.25 s of response instead of 1.5 s")
    args = ap.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    model = load_model(MODEL)
    wm = mesh_frequencies(565.0)
    ratio = np.prod([1 + zr / zs for zs, zr in TEETH])
    with open(MODEL, "rb") as fh:
        sun_radius = tomllib.load(fh)["stage"][0]["sun"]["radius_m"]
    loads = {"stage1.sun.u": 72e3 / ratio / sun_radius}  # input torque balancing the 72 kN m output load
    res = forced_response(model, wm, eps=0.1, duration=0.25 if args.quick else 1.5, loads=loads,
                          te_amplitude=10e-6, rayleigh=(5.0, 5e-5))
    res.to_csv(args.out / "xiao_2016_response.csv", labels=RINGS,
               meta={"model": f"Xiao et al. 2016 three-stage train ({MODEL.name}), 565 rpm input, 72 kN m",
                     "eps_convention": EPS_CONVENTION, "nominal_eps": 0.1})
    spectra = {lab: res.spectrum(lab) for lab in RINGS}
    f = spectra[RINGS[0]][0]
    write_csv(args.out / "xiao_2016_spectra.csv",
              {column("frequency", "Hz"): f, **{column(f"{lab}_amplitude", "m"): spectra[lab][1] for lab in RINGS}},
              {"model": f"Xiao et al. 2016 three-stage train ({MODEL.name}), 565 rpm input, 72 kN m",
               "frequency_scale_rad_s": 2 * np.pi, "frequency_unit": "Hz", "eps_convention": EPS_CONVENTION,
               "nominal_eps": 0.1, "method": "amplitude spectra of the forced response (instab.gears.lumped.response)"},
              "response spectra")
    fig, axes = plt.subplots(2, 1, figsize=(9, 6.5))
    for lab in RINGS:
        axes[0].plot(res.t, 1e6 * res.dof(lab), lw=0.7, label=lab)
        axes[1].semilogy(spectra[lab][0], 1e6 * spectra[lab][1], lw=0.7, label=lab)
    for w_ in wm.values():
        axes[1].axvline(w_ / (2 * np.pi), color="gray", lw=0.5, ls="--")
    axes[0].set(xlabel="t [s]", ylabel="ring rotation u = r theta [um]",
                title="Xiao et al. 2016 three-stage train: ring response (565 rpm, 72 kN m)")
    axes[1].set(xlabel="frequency [Hz] (dashed: stage mesh frequencies)", ylabel="amplitude [um]", xlim=(0, 1100), ylim=(1e-6, None))
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out / "xiao_2016_response.png", dpi=120)
    plt.close(fig)
    print("mesh frequencies [Hz]: " + ", ".join(f"{k} {v / (2 * np.pi):.2f}" for k, v in wm.items()))
    print(f"Newmark steps: {res.steps}")
    for lab in RINGS:
        x = res.dof(lab)[res.t.size // 4:]
        fr, A = spectra[lab]
        top = np.argsort(A)[::-1]
        peaks = []
        for i in top:
            if all(abs(fr[i] - p) > 3.0 for p in peaks):
                peaks.append(fr[i])
            if len(peaks) == 3:
                break
        print(f"{lab}: peak-to-peak {1e6 * (x.max() - x.min()):.3f} um; main peaks "
              + ", ".join(f"{p:.1f} Hz" for p in peaks))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
