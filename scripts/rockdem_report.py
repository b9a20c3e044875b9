#!/usr/bin/env python3
"""report.html: one self-contained page per rockdem results directory.

The page has the numbers a lab report gives, the figures (embedded, so the file can be mailed or
archived alone), the warnings, the results of the runs below it, the resolved configuration and the
list of files. It needs only Python's standard library; the figures are drawn beforehand by
rockdem_plot.py (the page shows those present). No date or host is written: the same results give
the same page.
"""
import base64
import html
import json
import os
import re
import sys

MPA = 1e-6

# The figures in the order a reader wants them, with what each shows.
FIGURES = [
    ("stress_strain.png", "Stress against axial, lateral and volumetric strain: to the peak, and the whole test."),
    ("cracks.png", "Cracks by type (percentage of the bonds) against axial strain, with the stress; "
                   "crack initiation and crack damage marked."),
    ("crack_map.png", "Cracks in the central slab of the specimen, seen from the side."),
    ("deformation.png", "The central slab of the last ParaView frame: displacement beyond the "
     "homogeneous deformation, and damage."),
    ("envelope.png", "Peak strength against confinement with the Hoek-Brown and Mohr-Coulomb fits."),
    ("mohr.png", "Mohr circles at the peak with the Mohr-Coulomb line."),
    ("calibration.png", "Difference to each target along the calibration's simulations."),
    ("resolution.png", "E, nu, sigma_t and sigma_c against the particles across the specimen: each "
                       "seed a dot, the mean a line, the grey band 5 % about the finest resolution's mean."),
    ("size.png", "Strength and stiffness against the specimen width at a fixed grain size: each seed a "
                 "dot, the mean a line; dashed, the size effect of rock, sigma(50 mm) (50 mm / d)^0.18."),
]


def kind_of(d):
    """What a results directory holds, from the files rockdem writes (None: not one of ours)."""
    has = lambda name: os.path.isfile(os.path.join(d, name))  # noqa: E731
    if has("fit.json") and has("envelope.csv"):
        return "envelope"
    if has("calibration.json"):
        return "calibration"
    if has("lab_report.json"):
        return "tests"
    if has("resolution.csv"):
        return "study"
    if has("size.csv"):
        return "size"
    if has("summary.json") and has("series.csv"):
        return "run"
    if has("report.md"):
        return "document"
    return None


def load_json(path):
    with open(path) as f:
        return json.load(f)


def esc(x):
    return html.escape(str(x), quote=True)


def num(v, fmt="{:.3g}", scale=1.0, unit=""):
    if v is None or (isinstance(v, float) and v != v):
        return "—"
    return fmt.format(v * scale if scale != 1.0 else v) + (" " + unit if unit else "")


def table(rows, head=None):
    out = ["<table>"]
    if head:
        out.append("<tr>" + "".join(f"<th>{esc(h)}</th>" for h in head) + "</tr>")
    for r in rows:
        out.append("<tr>" + "".join(f"<td>{c}</td>" for c in r) + "</tr>")
    out.append("</table>")
    return "\n".join(out)


def is_elastic_nu(nu):
    """Whether nu can be an isotropic elastic material's, -1 < nu < 0.5 (the engine's
    is_elastic_poisson_ratio; outside, cracking inside the fit window)."""
    return -1.0 < nu < 0.5


# Beside the peak of a test that stopped (on its strain or step limit) while
# its stress still rose: no peak, only a lower bound of the strength.
NOT_A_PEAK = (' <span class="warn">not a peak: the stress had not fallen when the test stopped, '
              'a lower bound</span>')


def before_first_crack(before):
    """E and nu again over the window before the first crack (before_first_crack
    of summary.json and lab_report.json, since 2026-12-21), when it fell inside
    the E, nu window: no crack inside it."""
    window = before["modulus_fit_range"]
    text = (num(before.get("young_modulus"), "{:.2f}", 1e-9, "GPa") + ", &nu; " +
            num(before.get("poisson_ratio"), "{:.3f}") +
            f" (fit {100 * window[0]:.0f}–{100 * window[1]:.0f} % of the peak")
    if before.get("gauge_young_modulus") is not None:
        text += ("; the gauge's " + num(before["gauge_young_modulus"], "{:.2f}", 1e-9, "GPa") +
                 ", &nu; " + num(before.get("gauge_poisson_ratio"), "{:.3f}"))
    return text + ")"


def not_a_peak(passed):
    """NOT_A_PEAK for a peak_passed of false; nothing for true or for a file of a build
    before peak_passed (None)."""
    return NOT_A_PEAK if passed is False else ""


def run_numbers(summary):
    """The run's numbers as (section, rows of (quantity, value)) pairs; values are HTML."""
    test, sp, r, run = summary["test"], summary.get("specimen", {}), summary.get("results", {}), summary.get("run", {})
    rmin, rmax = sp.get("rmin"), sp.get("rmax")
    specimen = [
        ("shape", esc(sp.get("shape", "—"))),
        ("spheres", num(sp.get("particles"), "{:,}")),
        ("bonds", num(sp.get("bonds"), "{:,}")),
        ("interaction range &gamma;<sub>int</sub>", num(sp.get("gamma_int"), "{:.4f}")),
        ("coordination number N", num(sp.get("coordination_number"), "{:.2f}")),
        ("porosity", num(sp.get("porosity"), "{:.3f}")),
        ("R<sub>min</sub>, R<sub>max</sub>", f"{num(rmin, '{:.3f}', 1e3)} – {num(rmax, '{:.3f}', 1e3, 'mm')}"
                                             + (f" (R<sub>max</sub>/R<sub>min</sub> {rmax / rmin:.3f})" if rmin and rmax else "")),
    ]
    peak = r.get("peak_stress")
    nu = r.get("poisson_ratio")
    def nu_with_flag(v):
        text = num(v, "{:.3f}")
        if v is not None and not is_elastic_nu(v):
            text += f' <span class="warn">not an elastic value: {not_elastic_cause(r)}</span>'
        return text

    nu_text = nu_with_flag(nu)
    fit = r.get("modulus_fit_range")
    fit_text = f" (secant fit {100 * fit[0]:.0f}–{100 * fit[1]:.0f} % of the peak)" if fit and fit[1] <= 1 else (
        f" (fit {fit[0] * MPA:.0f}–{fit[1] * MPA:.0f} MPa)" if fit else "")

    def of_peak(key):
        v = r.get(key)
        if v is None:  # null: the analysis could not read it off (summary.json)
            return '<span class="note">not found</span>'
        if not peak:
            return num(v, "{:.1f}", MPA, "MPa")
        return f"{v * MPA:.1f} MPa ({v / peak:.2f} of the peak)"

    # summary.json's peak_passed: absent before 2026-12-21.
    not_passed = not_a_peak(r.get("peak_passed"))
    if test == "tension":
        results = [("tensile strength &sigma;<sub>t</sub>", num(peak, "{:.2f}", MPA, "MPa") + not_passed),
                   ("strain at the peak", num(r.get("peak_strain"), "{:.4f}", 100, "%"))]
    else:
        results = [("peak &sigma;<sub>1</sub>&minus;&sigma;<sub>3</sub>" + (" = &sigma;<sub>c</sub>" if test == "ucs" else ""),
                    num(peak, "{:.1f}", MPA, "MPa") + not_passed),
                   ("&sigma;<sub>1</sub> at the peak", num(r.get("peak_axial_stress"), "{:.1f}", MPA, "MPa")),
                   ("axial strain at the peak", num(r.get("peak_strain"), "{:.4f}", 100, "%")),
                   ("residual &sigma;<sub>1</sub>&minus;&sigma;<sub>3</sub>", num(r.get("residual_stress"), "{:.1f}", MPA, "MPa"))]
    # Fewer than two records in the fit window: no E, no nu (not 0.00 GPa).
    points = r.get("modulus_fit_points")
    measured = not isinstance(points, int) or points >= 2
    if measured:
        results += [("Young's modulus E", num(r.get("young_modulus"), "{:.2f}", 1e-9, "GPa") + esc(fit_text)),
                    ("Poisson's ratio &nu;", nu_text)]
    else:
        results += [("Young's modulus E, Poisson's ratio &nu;",
                     f'<span class="warn">not measured: {points} record(s) in the fit window</span>{esc(fit_text)}')]
    if r.get("cracks_in_fit_window") is not None:
        first = r.get("first_crack_stress")
        results.append(("cracks inside the E, &nu; fit window",
                        num(r.get("cracks_in_fit_window"), "{:,}") +
                        (f"; the first crack at {first / peak:.2f} of the peak" if first is not None and peak
                         else "; no crack before the peak")))
    if measured and r.get("before_first_crack"):
        results.append(("E, &nu; before the first crack", before_first_crack(r["before_first_crack"])))
    if r.get("initial_poisson_ratio") is not None:
        results.append(("initial &nu; (low stress)", num(r.get("initial_poisson_ratio"), "{:.3f}")))
    if measured and r.get("gauge_young_modulus") is not None:  # the middle half, without the platen contacts
        results += [("E, &nu; by a gauge on the middle half",
                     num(r.get("gauge_young_modulus"), "{:.2f}", 1e-9, "GPa") + ", &nu; "
                     + nu_with_flag(r.get("gauge_poisson_ratio")))]
    if test != "tension":
        results += [("crack initiation &sigma;<sub>ci</sub>", of_peak("crack_initiation_stress")),
                    ("crack damage &sigma;<sub>cd</sub>", of_peak("crack_damage_stress")),
                    ("cracks at &sigma;<sub>ci</sub> / &sigma;<sub>cd</sub> / peak",
                     " / ".join(num(r.get(k), "{:,}") for k in ("cracks_at_crack_initiation", "cracks_at_crack_damage", "cracks_at_peak"))),
                    ("tensile / shear cracks at the peak",
                     f"{num(r.get('tensile_cracks_at_peak'), '{:,}')} / {num(r.get('shear_cracks_at_peak'), '{:,}')}")]
    results.append(("tensile / shear cracks at the end",
                    f"{num(r.get('tensile_cracks'), '{:,}')} / {num(r.get('shear_cracks'), '{:,}')}"))
    if r.get("max_unbalanced_force_ratio_before_peak") is not None:
        results.append(("largest unbalanced force ratio before the peak", num(r.get("max_unbalanced_force_ratio_before_peak"), "{:.3g}")))
    runrows = [("steps", num(run.get("steps"), "{:,.0f}")),
               ("time step", num(run.get("time_step"), "{:.3g}", 1.0, "s")),
               ("strain rate", num(run.get("strain_rate"), "{:.3g}", 1.0, "1/s")),
               ("loading", esc(run.get("loading", "constant")) +
                (" (rate × {:.3g} to {:.3g} of the strain rate)".format(*run["rate_factor_range"])
                 if run.get("loading") == "adaptive" and run.get("rate_factor_range") else "")),
               ("wall time", num(run.get("wall_seconds"), "{:.1f}", 1.0, "s")),
               ("OpenMP threads", num(run.get("threads"), "{:.0f}")),
               ("stopped because", esc(run.get("stop_reason", "—")))]
    return [("Specimen", specimen), ("Results", results), ("Run", runrows)]


def sections_table(sections):
    out = []
    for title, rows in sections:
        out.append(f"<h3>{esc(title)}</h3>")
        out.append(table([(q, v) for q, v in rows]))
    return "\n".join(out)


def subruns(d):
    """The run directories directly below d, sorted: (name, summary)."""
    found = []
    for name in sorted(os.listdir(d)):
        p = os.path.join(d, name, "summary.json")
        if os.path.isfile(p):
            try:
                found.append((name, load_json(p)))
            except (OSError, ValueError):
                continue
    return found


def subruns_table(d):
    rows = []
    for name, s in subruns(d):
        r = s.get("results", {})
        conf = s.get("config", {}).get("test", {}).get("confining_stress", 0) if s.get("test") == "triaxial" else 0
        link = f'<a href="{esc(name)}/report.html">{esc(name)}</a>' if os.path.isfile(
            os.path.join(d, name, "report.html")) else esc(name)
        rows.append((link, esc(s.get("test", "")), num(conf, "{:g}", MPA),
                     num(r.get("peak_stress"), "{:.2f}", MPA), num(r.get("young_modulus"), "{:.2f}", 1e-9),
                     num(r.get("poisson_ratio"), "{:.3f}"), num(s.get("run", {}).get("steps"), "{:,.0f}"),
                     esc(s.get("run", {}).get("stop_reason", ""))))
    if not rows:
        return ""
    return "<h2>Runs in this directory</h2>\n" + table(
        rows, ["run", "test", "σ3 [MPa]", "peak σ1−σ3 or σt [MPa]", "E [GPa]", "ν", "steps", "stopped because"])


def warnings_of(d, kind):
    ws = []
    sources = [load_json(os.path.join(d, "summary.json"))] if kind == "run" else [s for _, s in subruns(d)]
    for s in sources:
        ws += s.get("specimen", {}).get("warnings", []) + s.get("warnings", [])
        if s.get("results", {}).get("peak_passed") is False:
            ws.append(f"the {s.get('test', '')} test stopped ({s.get('run', {}).get('stop_reason', '')}) "
                      "before its stress fell: its peak is a lower bound of the strength, not a peak")
    for name in ("lab_report.json", "calibration.json"):
        if os.path.isfile(os.path.join(d, name)):
            ws += load_json(os.path.join(d, name)).get("warnings", [])
    seen, out = set(), []
    for w in ws:
        if w not in seen:
            seen.add(w)
            out.append(w)
    return out


def inline_md(text):
    t = esc(text)
    t = re.sub(r"`([^`]+)`", r"<code>\1</code>", t)
    t = re.sub(r"\*\*([^*]+)\*\*", r"<b>\1</b>", t)
    t = re.sub(r"\[([^\]]+)\]\(([^)]+)\)", r'<a href="\2">\1</a>', t)
    return t


def markdown(md):
    """The markdown rockdem writes (headings, paragraphs, lists, tables) as HTML."""
    out, para, rows, items = [], [], [], []

    def flush():
        if para:
            out.append("<p>" + inline_md(" ".join(para)) + "</p>")
            para.clear()
        if items:
            out.append("<ul>" + "".join(f"<li>{inline_md(i)}</li>" for i in items) + "</ul>")
            items.clear()
        if rows:
            cells = [[c.strip() for c in r.strip().strip("|").split("|")] for r in rows]
            body = [c for c in cells[1:] if not all(re.fullmatch(r":?-+:?", x or "-") for x in c)]
            out.append(table([[inline_md(x) for x in c] for c in body], cells[0]))
            rows.clear()

    for line in md.splitlines():
        s = line.strip()
        if not s:
            flush()
        elif s.startswith("#"):
            flush()
            level = min(len(s) - len(s.lstrip("#")) + 1, 4)
            out.append(f"<h{level}>{inline_md(s.lstrip('#').strip())}</h{level}>")
        elif s.startswith("|"):
            if para or items:
                flush()
            rows.append(s)
        elif s.startswith("- ") or s.startswith("* "):
            if para or rows:
                flush()
            items.append(s[2:])
        elif items and line.startswith("  "):
            items[-1] += " " + s
        else:
            if rows:
                flush()
            para.append(s)
    flush()
    return "\n".join(out)


def figure_html(d, name, caption):
    with open(os.path.join(d, name), "rb") as f:
        data = base64.b64encode(f.read()).decode("ascii")
    return (f'<figure><img src="data:image/png;base64,{data}" alt="{esc(name)}">'
            f"<figcaption>{esc(name)}: {esc(caption)}</figcaption></figure>")


def figures(d, kind):
    out = [figure_html(d, n, c) for n, c in FIGURES if os.path.isfile(os.path.join(d, n))]
    # The figures of what lies below, on the one page: each test's curves
    # (--tests), each envelope (validate).
    below = []
    if kind == "tests":
        below = [(name, FIGURES[:2]) for name, _ in subruns(d)]
    elif kind == "document":
        below = [(name, FIGURES[3:5]) for name in sorted(os.listdir(d))
                 if kind_of(os.path.join(d, name)) == "envelope"]
    for name, which in below:
        for n, c in which:
            if os.path.isfile(os.path.join(d, name, n)):
                out.append(figure_html(os.path.join(d, name), n, c).replace(
                    f"<figcaption>{esc(n)}", f"<figcaption>{esc(name)}/{esc(n)}"))
    if not out:
        return ('<h2>Figures</h2><p class="note">No figures in this directory (none are drawn with '
                "output.plots = false; <code>rockdem plot DIR</code> draws them and remakes this page).</p>")
    return "<h2>Figures</h2>\n" + "\n".join(out)


def envelope_numbers(d):
    fit = load_json(os.path.join(d, "fit.json"))
    rows = []
    hb, mc, bl = fit.get("hoek_brown", {}), fit.get("mohr_coulomb", {}), fit.get("bilinear", {})
    # fit.json says when a fit is no failure envelope (peaks that rise less than sigma3), and why.
    def fit_row(name, f, numbers):
        ok = f.get("valid", True)
        rows.append((name, numbers if ok else f'<span class="warn">{esc(f.get("problem", "no failure envelope"))}</span>'))
    fit_row("Hoek-Brown", hb, f"&sigma;<sub>c</sub> {num(hb.get('sigma_c'), '{:.1f}', MPA, 'MPa')}, "
                              f"m {num(hb.get('m'), '{:.2f}')}, s {num(hb.get('s'), '{:.3f}')}"
                              f"{' (s fixed)' if hb.get('s_fixed') else ''}, rms {num(hb.get('rms'), '{:.2f}', MPA, 'MPa')}")
    fit_row("Mohr-Coulomb", mc, f"c {num(mc.get('cohesion'), '{:.1f}', MPA, 'MPa')}, "
                                f"&phi; {num(mc.get('friction_angle_deg'), '{:.1f}')}&deg;, rms {num(mc.get('rms'), '{:.2f}', MPA, 'MPa')}")
    if bl.get("valid"):
        rows.append(("bilinear", f"slope {bl['slope_low']:.2f} below &sigma;<sub>3</sub> = {bl['break_sigma3'] * MPA:.1f} MPa, "
                                 f"{bl['slope_high']:.2f} above"))
    ref = fit.get("reference_hoek_brown")
    if ref:
        name = ref.get("name", "reference")
        rows.append(("reference Hoek-Brown" + ("" if name == "reference" else f" ({esc(name)})"),
                     f"&sigma;<sub>c</sub> {ref['sigma_c'] * MPA:.0f} MPa, m {ref['m']:.2f}, s {ref['s']:.2f}"))
    # An envelope on several specimens (--seeds): the fits above go through all their peaks;
    # fit.json's "specimens" has each one's fit alone and the peaks' spread.
    sp = fit.get("specimens")
    if sp:
        def pm(s, fmt, scale=1.0):
            if not s or s.get("mean") is None:
                return "&ndash;"
            text = fmt.format(s["mean"] * scale)
            return text + (f" &plusmn; {fmt.format(s['sd'] * scale)}" if s.get("sd") is not None else "")
        shb, smc = sp.get("hoek_brown", {}), sp.get("mohr_coulomb", {})
        n = sp.get("count", 0)
        rows.append((f"Hoek-Brown of each of the {n} specimens alone",
                     f"&sigma;<sub>c</sub> {pm(shb.get('sigma_c'), '{:.1f}', MPA)} MPa, m {pm(shb.get('m'), '{:.2f}')}"
                     + ("" if hb.get("s_fixed") else f", s {pm(shb.get('s'), '{:.3f}')}")
                     + f" ({shb.get('m', {}).get('n', 0)} of {n} an envelope)"))
        rows.append((f"Mohr-Coulomb of each of the {n} specimens alone",
                     f"c {pm(smc.get('cohesion'), '{:.1f}', MPA)} MPa, &phi; {pm(smc.get('friction_angle_deg'), '{:.1f}')}&deg;"
                     f" ({smc.get('cohesion', {}).get('n', 0)} of {n} an envelope)"))
        for c in sp.get("peaks", []):
            rows.append((f"peak &sigma;<sub>1</sub> at &sigma;<sub>3</sub> = {c['sigma3'] * MPA:g} MPa",
                         f"{pm(c.get('sigma1'), '{:.1f}', MPA)} MPa ({c.get('sigma1', {}).get('n', 0)} specimens)"))
    pts = []
    with open(os.path.join(d, "envelope.csv")) as f:
        head = f.readline().strip().split(",")
        for line in f:
            v = dict(zip(head, line.strip().split(",")))
            fl = lambda k: float(v[k]) if v.get(k) not in (None, "") else None  # noqa: E731
            nu = fl("poisson_ratio")
            rising = NOT_A_PEAK if v.get("peak_passed") == "0" else ""  # envelope.csv's 0 or 1
            pts.append((num(fl("confining_stress"), "{:g}", MPA),
                        num(fl("peak_axial_stress"), "{:.1f}", MPA) + rising,
                        num(fl("peak_strain"), "{:.3f}", 100), num(fl("young_modulus"), "{:.1f}", 1e-9),
                        num(nu, "{:.3f}") + (not_elastic_note("poisson_ratio", [nu]) if nu is not None else ""),
                        esc(v.get("seed", "")), esc(v.get("dir", ""))))
    # Two loadings, as the paper's (src/analysis/envelope.hpp): a reader of the intercept must know.
    loading = ('<p class="note">σ3 = 0 is the uniaxial test between the config\'s platens (their friction, '
               "test.platen_friction); σ3 &gt; 0 the triaxial test between six frictionless servo-controlled "
               "walls, as in the paper.</p>\n")
    return ("<h2>Fits</h2>\n" + table(rows) + "\n<h2>Points</h2>\n" + loading +
            table(pts, ["σ3 [MPa]", "peak σ1 [MPa]", "strain at peak [%]", "E [GPa]", "ν", "packing seed", "directory"]))


def tests_numbers(d):
    lab = load_json(os.path.join(d, "lab_report.json"))
    p = lab.get("properties", {})
    window = f", {esc(p['fit_window'])}" if p.get("fit_window") else ""
    if isinstance(p.get("cracks_in_fit_window"), int):
        window += f", {p['cracks_in_fit_window']:,} cracks inside it"

    def nu(key):
        v = p.get(key)
        return num(v, "{:.3f}") + (not_elastic_note(key, [v]) if isinstance(v, (int, float)) else "")

    def strength(key, digits, passed):
        # Earlier builds wrote no peak_passed: nothing said then.
        return num(p.get(key), digits, MPA, "MPa") + not_a_peak(p.get(passed))

    rows = [(f"Young's modulus E (UCS, platens{window})", num(p.get("young_modulus"), "{:.2f}", 1e-9, "GPa")),
            (f"Poisson's ratio &nu; (UCS, platens{window})", nu("poisson_ratio"))]
    if isinstance(p.get("gauge_young_modulus"), (int, float)):
        rows += [("E by a gauge on the middle half", num(p.get("gauge_young_modulus"), "{:.2f}", 1e-9, "GPa")),
                 ("&nu; by a gauge on the middle half", nu("gauge_poisson_ratio"))]
    if p.get("before_first_crack"):
        rows.append(("E, &nu; before the first crack (UCS)", before_first_crack(p["before_first_crack"])))
    lower = p.get("compressive_peak_passed") is False or p.get("tensile_peak_passed") is False
    rows += [("uniaxial compressive strength &sigma;<sub>c</sub>",
              strength("compressive_strength", "{:.1f}", "compressive_peak_passed")),
             ("tensile strength &sigma;<sub>t</sub>", strength("tensile_strength", "{:.2f}", "tensile_peak_passed")),
             ("&sigma;<sub>c</sub>/&sigma;<sub>t</sub>", num(p.get("strength_ratio"), "{:.1f}")
              + (' <span class="warn">of a lower bound</span>' if lower else ""))]
    for t in lab.get("triaxial", []):
        rows.append((f"peak &sigma;<sub>1</sub> at &sigma;<sub>3</sub> = {t['confining_stress'] * MPA:g} MPa",
                     num(t.get("peak_axial_stress"), "{:.1f}", MPA, "MPa")
                     + not_a_peak(t.get("peak_passed"))))
    return "<h2>Properties</h2>\n" + table(rows)


def calibration_numbers(d):
    cal = load_json(os.path.join(d, "calibration.json"))
    rows = [("result", "converged" if cal.get("converged") else '<span class="warn">not converged</span>'),
            ("simulations", num(cal.get("simulations"), "{}")),
            ("points (tension + compression each)", num(cal.get("points"), "{}")),
            ("result: the best point", num(cal.get("best_point"), "{}")),
            ("its largest error", f"{100 * cal['best_error']:.1f} % on {esc(cal.get('best_error_on', ''))}"
             if isinstance(cal.get("best_error"), (int, float)) else "&ndash;"),
            ("config written", esc(cal.get("config", "")))]
    # With nu out of reach the best point is chosen with nu aimed at the model's limit: its
    # error by that norm, which is what made it the best (older searches did not write it).
    aimed, plain = cal.get("best_aimed_error_in_tolerances"), cal.get("best_error_in_tolerances")
    if isinstance(aimed, (int, float)) and isinstance(plain, (int, float)) and (
            abs(aimed - plain) > 1e-12 or cal.get("best_aimed_error_on") != cal.get("best_error_on")):
        rows.insert(-1, (f"chosen on: &nu; aimed at {num(cal.get('poisson_limit'), '{:.2f}')}",
                         f"{100 * cal['best_aimed_error']:.1f} % on {esc(cal.get('best_aimed_error_on', ''))}"
                         f", {aimed:.2f} of its tolerance"))
    return "<h2>Calibration</h2>\n" + table(rows)


TITLES = {"run": "{test} test", "envelope": "Failure envelope", "tests": "Laboratory report",
          "calibration": "Calibration", "study": "Resolution study", "size": "Size study",
          "document": "Report"}

# The properties of a resolution study: (name, test, column, scale, unit).
# E gauge: the UCS modulus of the middle half read on its particles, without
# the platen contacts (older studies did not write it).
STUDY_PROPERTIES = [("E", "ucs", "young_modulus", 1e-9, "GPa"), ("ν", "ucs", "poisson_ratio", 1.0, ""),
                    ("σt", "tension", "peak_stress", MPA, "MPa"), ("σc", "ucs", "peak_stress", MPA, "MPa"),
                    ("E gauge", "ucs", "gauge_young_modulus", 1e-9, "GPa")]


def study_table(d):
    """Per sphere count: the mean and the seeds' spread of each property, and the difference of
    the mean to the finest resolution's."""
    import csv
    import statistics
    with open(os.path.join(d, "resolution.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    counts = sorted({int(r["spheres"]) for r in rows})
    finest = counts[-1]

    def values(n, test, col):
        return [float(r[col]) for r in rows
                if int(r["spheres"]) == n and r["test"] == test and r.get(col) not in (None, "", "nan")]

    out = []
    for n in counts:
        across = [float(r["particles_across"]) for r in rows if int(r["spheres"]) == n]
        cells = [f"{n:,}", f"{statistics.mean(across):.1f}", str(len({r['seed'] for r in rows if int(r['spheres']) == n}))]
        # The bonding held (older studies did not write it).
        for col, digits in (("gamma_int", "{:.3f}"), ("coordination", "{:.2f}"), ("interior_coordination", "{:.2f}")):
            b = [float(r[col]) for r in rows if int(r["spheres"]) == n and r.get(col) not in (None, "", "nan")]
            cells.append(digits.format(statistics.mean(b)) if b else "—")
        for name, test, col, scale, unit in STUDY_PROPERTIES:
            v, ref = values(n, test, col), values(finest, test, col)
            if not v:
                cells.append("—")
                continue
            m = statistics.mean(v)
            spread = f" ± {statistics.stdev(v) * scale:.3g}" if len(v) > 1 else ""
            diff = f" ({100 * (m / statistics.mean(ref) - 1):+.1f} %)" if ref and n != finest else ""
            of_n = [r for r in rows if int(r["spheres"]) == n and r["test"] == test]
            cells.append(f"{m * scale:.3g}{spread}{diff}{not_elastic_note(col, v)}{lower_bound_note(col, of_n)}")
        out.append(cells)
    head = (["spheres", "particles across", "seeds", "γint", "N", "N inside"]
            + [f"{p[0]} [{p[4]}]" if p[4] else p[0] for p in STUDY_PROPERTIES])
    return ("<h2>Resolution</h2>\n<p>Mean ± standard deviation over the seeds; in brackets the difference "
            "of the mean to the finest resolution's.</p>\n" + table(out, head))


def not_elastic_cause(r):
    """Why a test's nu outside (-1, 0.5) is not elastic, as its summary.json
    results r show it (the command line's not_elastic_cause, app/commands.hpp;
    earlier builds wrote no cracks_before_fit_window)."""
    if r.get("cracks_in_fit_window", 1) > 0:
        return "cracking inside the fit window"
    if r.get("cracks_before_fit_window", 0) > 0:
        return f"cracking before the fit window ({r['cracks_before_fit_window']:,} cracks)"
    return "outside (&minus;1, 0.5) though no bond broke before or in the fit window"


def not_elastic_note(col, v):
    """For a Poisson's ratio column, how many of the values v are not elastic
    (is_elastic_nu): "" when none."""
    if "poisson" not in col:
        return ""
    return count_note(sum(1 for x in v if not is_elastic_nu(x)), len(v),
                      "not elastic: cracking in the fit window")


def lower_bound_note(col, rows):
    """For a peak column, how many of the study's rows (its CSV's) stopped
    before the stress fell from their peak (peak_passed 0: a lower bound of
    the strength; the column is empty in studies before 2026-12-21): "" when
    none."""
    if col != "peak_stress":
        return ""
    return count_note(sum(1 for r in rows if r.get("peak_passed") == "0"), len(rows),
                      "not a peak: a lower bound")


def count_note(bad, n, what):
    """" (bad of n what)" for a table cell over n values, " (what)" for one,
    "" when none is bad."""
    if not bad:
        return ""
    return f" ({'' if n == 1 else f'{bad} of {n} '}{what})"


# Hoek and Brown (1980): the UCS of a rock core of diameter d [mm] against a
# 50 mm core's, sigma_c(d) = sigma_c(50) (50 / d)^0.18, from about 10 to 200 mm.
SIZE_EFFECT_EXPONENT = 0.18


def read_size_rows(d):
    """The rows of a size study's size.csv."""
    import csv
    with open(os.path.join(d, "size.csv"), newline="") as f:
        return list(csv.DictReader(f))


def size_means(rows, test, col):
    """Per width [mm]: the values over the seeds of one test's column."""
    out = {}
    for r in rows:
        if r["test"] == test and r.get(col) not in (None, "", "nan"):
            out.setdefault(1e3 * float(r["width"]), []).append(float(r[col]))
    return dict(sorted(out.items()))


def size_exponent(means):
    """The least-squares exponent b of sigma ∝ d^-b over the widths' means (None below two)."""
    import math
    if len(means) < 2:
        return None
    x = [math.log(d) for d in means]
    y = [math.log(sum(v) / len(v)) for v in means.values()]
    mx, my = sum(x) / len(x), sum(y) / len(y)
    sxx = sum((a - mx) ** 2 for a in x)
    return -sum((a - mx) * (b - my) for a, b in zip(x, y)) / sxx if sxx > 0 else None


def size_reference_width(means):
    """The width the size effect is anchored at: the one closest to 50 mm."""
    widths = list(means)
    return min(widths, key=lambda w: abs(w - 50.0))


def size_table(d):
    """Per width: spheres, the mean and spread of each property, the ratio of the strength to the
    reference width's, and the ratio Hoek and Brown's size effect predicts."""
    import statistics
    rows = read_size_rows(d)
    widths = sorted({1e3 * float(r["width"]) for r in rows})
    head = ["width [mm]", "spheres", "seeds"]
    cols = []
    for name, test, col, scale, unit in STUDY_PROPERTIES:
        means = size_means(rows, test, col)
        if means:
            cols.append((name, test, col, scale, unit, means))
            head.append(f"{name} [{unit}]" if unit else name)
    strengths = [c for c in cols if c[0] in ("σc", "σt")]
    for c in strengths:
        head.append(f"{c[0]} / {c[0]}(ref)")
    head.append("(50/d)^0.18 ratio")
    ref = size_reference_width(strengths[0][5]) if strengths else widths[0]
    out = []
    for w in widths:
        mine = [r for r in rows if abs(1e3 * float(r["width"]) - w) < 1e-9]
        cells = [f"{w:g}", f"{int(mine[0]['spheres']):,}", str(len({r['seed'] for r in mine}))]
        for name, test, col, scale, unit, means in cols:
            v = means.get(w)
            if not v:
                cells.append("—")
                continue
            spread = f" ± {statistics.stdev(v) * scale:.3g}" if len(v) > 1 else ""
            of_w = [r for r in mine if r["test"] == test]
            cells.append(f"{statistics.mean(v) * scale:.3g}{spread}{not_elastic_note(col, v)}"
                         f"{lower_bound_note(col, of_w)}")
        for c in strengths:
            v, r0 = c[5].get(w), c[5].get(ref)
            cells.append(f"{statistics.mean(v) / statistics.mean(r0):.3f}" if v and r0 else "—")
        cells.append(f"{(ref / w) ** SIZE_EFFECT_EXPONENT:.3f}")
        out.append(cells)
    fits = []
    for c in strengths:
        b = size_exponent(c[5])
        if b is not None:
            fits.append(f"{c[0]} ∝ d^−{b:.3f}" if b >= 0 else f"{c[0]} ∝ d^+{-b:.3f}")
    return ("<h2>Size effect</h2>\n<p>The same rock and grain size at each width (the sphere count grows "
            f"with the volume). Mean ± standard deviation over the seeds; the strength ratios are to the "
            f"{ref:g} mm specimen's, beside Hoek and Brown's (50/d)^0.18 anchored there. Fitted over the "
            f"widths: {', '.join(fits) or '—'} (rock: d^−0.18).</p>\n" + table(out, head))


STYLE = """
body{font-family:sans-serif;max-width:1150px;margin:1.5em auto;padding:0 1em;color:#222}
h1{font-size:1.6em;margin-bottom:.2em} h2{border-bottom:1px solid #ccc;padding-bottom:.15em;margin-top:1.4em}
table{border-collapse:collapse;margin:.5em 0} td,th{border:1px solid #ccc;padding:.25em .6em;text-align:left;vertical-align:top}
th{background:#f2f2f2} code,pre{background:#f6f6f6} pre{padding:.6em;overflow-x:auto;font-size:.85em}
figure{margin:1em 0} figure img{max-width:100%;border:1px solid #eee} figcaption{font-size:.9em;color:#555}
.warn{color:#a40000;font-weight:bold} .note{color:#555} .sub{color:#555;margin-top:0}
"""

# Counts the figures the browser could decode: the page says so, and the
# suite reads it back from headless Chromium.
SCRIPT = """<script>
window.addEventListener('load', function () {
  var imgs = Array.prototype.slice.call(document.images);
  var ok = imgs.filter(function (i) { return i.complete && i.naturalWidth > 0; }).length;
  document.body.setAttribute('data-figures', ok + '/' + imgs.length);
  var f = document.getElementById('figure-count');
  if (f) f.textContent = ok + ' of ' + imgs.length + ' figures shown.';
});
</script>"""


def write_report(d):
    kind = kind_of(d)
    if kind is None:
        raise SystemExit(f"rockdem report: '{d}' is not a rockdem results directory")
    parts = []
    summary = load_json(os.path.join(d, "summary.json")) if kind == "run" else None
    title = TITLES[kind].format(test=summary["test"].upper() if summary and summary["test"] == "ucs"
                                else (summary["test"].capitalize() if summary else ""))
    if kind == "document":  # the report's own title
        with open(os.path.join(d, "report.md")) as f:
            first = next((line for line in f if line.startswith("# ")), "# Report")
        title = first[2:].strip()
    version = summary.get("rockdem_version") if summary else None
    for name in ("lab_report.json", "calibration.json"):
        if not version and os.path.isfile(os.path.join(d, name)):
            version = load_json(os.path.join(d, name)).get("rockdem_version")
    parts.append(f"<h1>{esc(title)}</h1>")
    parts.append(f'<p class="sub">rockdem {esc(version or "")} results in <code>{esc(os.path.abspath(d))}</code>. '
                 '<span id="figure-count"></span></p>')
    ws = warnings_of(d, kind)
    if ws:
        parts.append("<h2>Warnings</h2>\n<ul>" + "".join(f'<li class="warn">{esc(w)}</li>' for w in ws) + "</ul>")
    if kind == "run":
        parts.append("<h2>Numbers</h2>\n" + sections_table(run_numbers(summary)))
    elif kind == "envelope":
        parts.append(envelope_numbers(d))
    elif kind == "tests":
        parts.append(tests_numbers(d))
    elif kind == "calibration":
        parts.append(calibration_numbers(d))
    elif kind == "study":
        parts.append(study_table(d))
    elif kind == "size":
        parts.append(size_table(d))
    parts.append(figures(d, kind))
    if os.path.isfile(os.path.join(d, "report.md")):
        with open(os.path.join(d, "report.md")) as f:
            parts.append('<div class="md">' + markdown(f.read()) + "</div>")
    parts.append(subruns_table(d))
    for name in ("calibrated.toml", "not-calibrated.toml", "config.toml"):
        p = os.path.join(d, name)
        if os.path.isfile(p):
            with open(p) as f:
                parts.append(f"<h2>Configuration ({esc(name)})</h2>\n<pre>{esc(f.read())}</pre>")
            break
    files = sorted(n for n in os.listdir(d) if n != "report.html" and not n.startswith("."))
    parts.append("<h2>Files</h2>\n<ul>" + "".join(
        f'<li><a href="{esc(n)}">{esc(n)}</a>' + ("/" if os.path.isdir(os.path.join(d, n)) else "") + "</li>"
        for n in files) + "</ul>")
    page = ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>{esc(title)} — rockdem</title><style>{STYLE}</style></head>\n<body>\n"
            + "\n".join(p for p in parts if p) + "\n" + SCRIPT + "\n</body></html>\n")
    path = os.path.join(d, "report.html")
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(page)
    os.replace(tmp, path)
    return path


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print("usage: rockdem_report.py RESULTS_DIR", file=sys.stderr)
        sys.exit(2)
    print(write_report(sys.argv[1]))
