"""The paper's findings (sections 5 and 6) checked one by one against the grid's tests: a verdict
for each, by unpaired tests and by tests paired by run seed."""

from __future__ import annotations

from gacc_ros.analysis.report.results import ABLATIONS, LESIONED, MAIN, env_key
from gacc_ros.analysis.report.summaries import spec_table
from gacc_ros.analysis.writers import cell

FLOOR = 0.01  # below 1% of the placeable blocks a comparison of methods says nothing


def _verdict(k: int, total: int, flat: bool = False, against: int = 0) -> str:
    """k of total cells agree with the paper; `against` cells significantly contradict it."""
    if total == 0:
        return "not tested (no such cells in this grid)"
    if flat:
        return "not testable (floor: every team compared placed under 1% of the placeable blocks)"
    if k == total:
        return "reproduced"
    if against and not k:
        return "reversed" if against == total else f"reversed in {against} of {total} cells"
    return "partly reproduced" if k else "not reproduced"


def _pair(r: dict | None) -> str:
    """'CONE 14.2 vs CCGA 9.1, p 0.003 (Bonferroni 0.009)' for one comparison."""
    if r is None:
        return "-"
    text = (f"{r['b'].upper()} {r['mean_b']:.2f} vs {r['a'].upper()} {r['mean_a']:.2f}, p {cell(r['p'], 3)}"
            f" (Bonferroni {cell(r['p_bonferroni'], 3)}{', significant' if r['significant'] else ''})")
    if r.get("n_pairs", 0) >= 2:
        text += (f", paired by seed ({r['n_pairs']} pairs) p {cell(r['p_paired'], 3)} (Bonferroni "
                 f"{cell(r['p_paired_bonferroni'], 3)}{', significant' if r['significant_paired'] else ''})")
    return text


def paired_view(sig: list[dict]) -> list[dict]:
    """The comparisons that have at least 2 pairs, with the paired test in the unpaired one's
    place: findings() over them gives each finding's verdict by paired tests."""
    return [{**r, "t": r["t_paired"], "p": r["p_paired"], "p_bonferroni": r["p_paired_bonferroni"],
             "significant": r["significant_paired"], "higher": r["higher_paired"]}
            for r in sig if r.get("n_pairs", 0) >= 2]


def findings(runs: list[dict], sig: list[dict], norm: list[dict], paper: dict) -> list[tuple[str, str, str, str]]:
    """(name, paper's claim, ours, verdict) for each of the paper's findings."""
    claims = (paper or {}).get("findings", {})
    t = _Tests(runs, sig)
    return [_methods_hard(t, claims), _methods_easy(t, claims), _lesion(t, claims), _ablation(t, claims),
            _specializations(runs, paper, claims), _normality(norm, claims)]


def _hard(e) -> bool:
    """Environments 4-10, where the paper finds CONE ahead."""
    return str(e).isdigit() and int(e) >= 4


def _everywhere(e) -> bool:
    return True


def _easy(e) -> bool:
    return not _hard(e)


class _Tests:
    """The run-level tests of a grid and the lookups the findings make in them."""

    def __init__(self, runs: list[dict], sig: list[dict]):
        self.runs = runs
        self.s = [r for r in sig if r["unit"] == "run"]
        allzero = all(r["placed"] == 0 for r in runs)
        self.zero_note = (" All evolved teams placed 0 blocks in every test lifetime, so no difference can appear."
                          if allzero else "")

    def flat(self, names, pred) -> bool:
        """Every run of these data sets in these environments placed nothing."""
        rs = [r for r in self.runs if r["dataset"] in names and pred(r["env"])]
        return bool(rs) and all(r["placed"] < FLOOR * max(1, r["max_placeable"]) for r in rs)

    def cells(self, fam, pred):
        return sorted({(r["env"], r["team"]) for r in self.s if r["family"] == fam and pred(r["env"])},
                      key=lambda c: (env_key(c[0]), c[1]))

    def get(self, fam, env, team, a, b):
        for r in self.s:
            if r["family"] == fam and r["env"] == env and r["team"] == team and {r["a"], r["b"]} == {a, b}:
                return r
        return None


def _methods_hard(t: _Tests, claims: dict) -> tuple[str, str, str, str]:
    """CONE against CCGA and MESP in environments 4-10."""
    get, zero_note = t.get, t.zero_note
    cs = [c for c in t.cells("methods", _hard) if get("methods", *c, "ccga", "cone") and get("methods", *c, "mesp", "cone")]
    win = [c for c in cs if all(get("methods", *c, o, "cone")["higher"] == "cone" for o in ("ccga", "mesp"))]
    lose = [c for c in cs if any(get("methods", *c, o, "cone")["higher"] == o for o in ("ccga", "mesp"))]
    higher = [c for c in cs if all(get("methods", *c, o, "cone")["mean_b"] > get("methods", *c, o, "cone")["mean_a"]
                                   for o in ("ccga", "mesp"))]
    detail = "; ".join(f"env {e} team {n}: " + ", ".join(_pair(get("methods", e, n, o, "cone")) for o in ("ccga", "mesp"))
                       for e, n in cs)
    return ("CONE vs CCGA/MESP, environments 4-10", claims.get("methods_4_10", ""),
            f"CONE significantly above both in {len(win)} of {len(cs)} (env, team) cells, significantly below "
            f"one of them in {len(lose)}; its mean is above both in {len(higher)} of {len(cs)}. {detail}.{zero_note}",
            _verdict(len(win), len(cs), t.flat(MAIN, _hard), len(lose)))


def _methods_easy(t: _Tests, claims: dict) -> tuple[str, str, str, str]:
    """No CONE advantage in environments 1-3."""
    get, s, zero_note = t.get, t.s, t.zero_note
    cs = t.cells("methods", _easy)
    quiet = [c for c in cs if not any(r["significant"] and r["higher"] == "cone" for r in s
                                      if r["family"] == "methods" and (r["env"], r["team"]) == c)]
    detail = "; ".join(f"env {e} team {n}: " + ", ".join(_pair(get("methods", e, n, o, "cone")) for o in ("ccga", "mesp"))
                       for e, n in cs)
    return ("CONE vs CCGA/MESP, environments 1-3", claims.get("methods_1_3", ""),
            f"no significant CONE advantage in {len(quiet)} of {len(cs)} cells. {detail}.{zero_note}",
            _verdict(len(quiet), len(cs), t.flat(MAIN, _easy)))


def _lesion(t: _Tests, claims: dict) -> tuple[str, str, str, str]:
    """Lesioned CONE teams below their unlesioned teams (6.2)."""
    get, zero_note = t.get, t.zero_note
    cs = [c for c in t.cells("lesion", _everywhere) if get("lesion", *c, "cone", LESIONED)]
    drop = [c for c in cs if get("lesion", *c, "cone", LESIONED)["higher"] == "cone"]
    cone_runs = [r for r in t.runs if r["dataset"] == LESIONED]
    with_c = sum(r["n_lesioned"] > 0 for r in cone_runs)
    detail = "; ".join(f"env {e} team {n}: {_pair(get('lesion', e, n, 'cone', LESIONED))}" for e, n in cs)
    return ("Lesion drop", claims.get("lesion", ""),
            f"lesioned teams significantly below unlesioned in {len(drop)} of {len(cs)} cells ({detail}); constructors "
            f"emerged (and were replaced) in {with_c} of {len(cone_runs)} CONE teams"
            + (" - with no constructor the lesioned team is the unlesioned one." if with_c == 0 else ".")
            + zero_note, _verdict(len(drop), len(cs), t.flat(("cone", LESIONED), _everywhere))
            if with_c else "not testable (no constructors emerged)")


def _ablation(t: _Tests, claims: dict) -> tuple[str, str, str, str]:
    """CONE above each of its ablations in environments 4-10, the ablations near CCGA/MESP."""
    get, s, zero_note = t.get, t.s, t.zero_note
    cs = t.cells("ablation", _hard)
    ok = []
    for c in cs:
        pairs = [get("ablation", *c, "cone", a) for a in ABLATIONS]
        pairs = [p for p in pairs if p]
        if pairs and all(p["higher"] == "cone" for p in pairs):
            ok.append(c)
    same = [r for r in s if r["family"] == "ablation" and r["a"] in ABLATIONS]
    comparable = sum(not r["significant"] for r in same)
    above = [c for c in cs if any((p := get("ablation", *c, "cone", a)) and p["higher"] == a for a in ABLATIONS)]
    detail = "; ".join(f"env {e} team {n}: " + ", ".join(_pair(get("ablation", e, n, "cone", a)) for a in ABLATIONS)
                       for e, n in cs)
    return ("Ablation collapse (CONE-1/2/3)", claims.get("ablation", ""),
            f"CONE significantly above every ablation in {len(ok)} of {len(cs)} cells of environments 4-10, "
            f"an ablation significantly above CONE in {len(above)}; "
            f"ablations comparable to CCGA/MESP in {comparable} of {len(same)} comparisons. {detail}.{zero_note}",
            _verdict(len(ok), len(cs), t.flat(("cone",) + ABLATIONS, _hard), len(above)))


def _specializations(runs: list[dict], paper: dict, claims: dict) -> tuple[str, str, str, str]:
    """Constructors emerge under CONE only, in environments 4-10 (5.2)."""
    recs, _ = spec_table(runs, paper)
    desc = "; ".join(f"{r['dataset']} envs {r['envs']}: constructor {r['constructor']:.2f}, constructor/idle "
                     f"{r['constructor_idle']:.2f}, idle {r['idle']:.2f}, any {r['any_specialised']:.2f}"
                     for r in recs if r["dataset"] in MAIN)
    cone_hard = [r for r in recs if r["dataset"] == "cone" and r["envs"] == "4-10"]
    others_c = [r for r in recs if r["dataset"] in ("ccga", "mesp") and r["constructor"] > 0]
    if cone_hard and cone_hard[0]["constructor"] > 0 and not others_c:
        verdict = "partly reproduced (constructors only under CONE)"
    elif cone_hard:
        verdict = "not reproduced"
    else:
        verdict = "not tested (no CONE teams in environments 4-10)"
    return ("Specializations (fraction of teams)", claims.get("specialization", ""), desc + ".", verdict)


def _normality(norm: list[dict], claims: dict) -> tuple[str, str, str, str]:
    """The run-level data sets normal by Lilliefors' KS (section 5)."""
    n = [r for r in norm if r["unit"] == "run" and r["normal"] is not None]
    k = sum(r["normal"] for r in n)
    untestable = sum(r["normal"] is None for r in norm if r["unit"] == "run")
    return ("Normality (KS)", claims.get("normality", ""),
            f"{k} of {len(n)} testable run-level data sets normal by Lilliefors' KS (p >= 0.05); {untestable} "
            f"not testable (fewer than 3 runs or zero variance).", _verdict(k, len(n)))
