"""Benchmark summaries in the layout of the paper's Tables I and II (methods as rows, the
three tiers of OC SE Exe GCR SR as columns), the paper's published rows beside ours
(labelled as the paper's), and a bar chart of SR per tier and method."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from imr.bench.runner import TaskRecord

TIERS = ("single", "simple", "complex")
METRICS = ("oc", "se", "exe", "gcr", "sr")
TIER_TITLES = {
    "single": "Single Robot",
    "simple": "Simple Multi-Robot",
    "complex": "Complex Multi-Robot",
}

#: The paper's published figures (IMR-LLM, Table I, GPT-4o unless noted), per tier OC SE Exe GCR SR.
PAPER_TABLE_I: dict[str, tuple[tuple[float, ...], ...]] = {
    "SMART-LLM": ((0.83, 0.70, 0.50, 0.50, 0.50), (0.67, 0.46, 0.46, 0.32, 0.20), (0.50, 0.04, 0.00, 0.03, 0.00)),
    "LaMMA-S": ((0.80, 0.80, 0.70, 0.70, 0.70), (0.71, 0.67, 0.40, 0.45, 0.33), (0.56, 0.26, 0.20, 0.33, 0.16)),
    "LaMMA-O": ((0.80, 0.80, 0.80, 0.80, 0.80), (0.71, 0.67, 0.53, 0.55, 0.46), (0.56, 0.26, 0.28, 0.37, 0.20)),
    "LiP-O": ((1.00, 1.00, 0.90, 0.90, 0.90), (0.93, 0.80, 0.73, 0.74, 0.73), (0.63, 0.28, 0.36, 0.42, 0.24)),
    "IMR-LLM (GPT-4o)": ((1.00, 1.00, 0.90, 0.98, 0.90), (1.00, 1.00, 0.87, 0.94, 0.87), (0.88, 0.75, 0.76, 0.79, 0.68)),
    "IMR-LLM (Qwen3-32B)": ((1.00, 1.00, 1.00, 1.00, 1.00), (1.00, 0.93, 0.87, 0.90, 0.87), (0.85, 0.71, 0.76, 0.79, 0.60)),
}  # fmt: skip

#: The paper's Table II (ablations, GPT-4o).
PAPER_TABLE_II: dict[str, tuple[tuple[float, ...], ...]] = {
    "Ours (w/ order)": ((1.00, 1.00, 0.90, 0.95, 0.90), (1.00, 0.67, 0.47, 0.42, 0.47), (0.85, 0.07, 0.08, 0.10, 0.00)),
    "Ours (w/ dependency)": ((1.00, 1.00, 0.90, 0.98, 0.90), (1.00, 0.73, 0.80, 0.80, 0.60), (0.83, 0.39, 0.44, 0.47, 0.36)),
    "Ours (w/o T)": ((1.00, 1.00, 0.80, 0.80, 0.80), (1.00, 1.00, 0.64, 0.74, 0.64), (0.88, 0.75, 0.48, 0.53, 0.44)),
    "Ours": ((1.00, 1.00, 0.90, 0.98, 0.90), (1.00, 1.00, 0.87, 0.94, 0.87), (0.88, 0.75, 0.76, 0.79, 0.68)),
}  # fmt: skip


def summarize(records: Sequence[TaskRecord]) -> dict[str, dict[str, dict[str, float]]]:
    """method -> tier -> metric -> mean (tiers with no task are left out)."""
    out: dict[str, dict[str, dict[str, float]]] = {}
    for method in dict.fromkeys(r.method for r in records):
        out[method] = {}
        for tier in TIERS:
            rows = [r for r in records if r.method == method and r.tier == tier]
            if rows:
                out[method][tier] = {
                    m: sum(getattr(r, m) for r in rows) / len(rows) for m in METRICS
                }
                out[method][tier]["tasks"] = len(rows)
    return out


def _header() -> list[str]:
    first = (
        "| method | "
        + " | ".join(f"{TIER_TITLES[t]} OC | SE | Exe | GCR | SR" for t in TIERS)
        + " |"
    )
    rule = "|---|" + "---|" * (len(TIERS) * len(METRICS))
    return [first, rule]


def _row(label: str, cells: Sequence[Sequence[float] | None]) -> str:
    parts = []
    for tier in cells:
        parts += ["-"] * len(METRICS) if tier is None else [f"{v:.2f}" for v in tier]
    return f"| {label} | " + " | ".join(parts) + " |"


def markdown_table(
    records: Sequence[TaskRecord],
    paper: dict[str, tuple[tuple[float, ...], ...]] | None = None,
    note: str = "",
) -> str:
    summary = summarize(records)
    lines = _header()
    for method, tiers in summary.items():
        lines.append(
            _row(
                f"**{method}** (ours)",
                [tuple(tiers[t][m] for m in METRICS) if t in tiers else None for t in TIERS],
            )
        )
    for label, figures in (paper or {}).items():
        lines.append(_row(f"{label} (paper's figures)", figures))
    counts = ", ".join(
        f"{t}: {sum(1 for r in records if r.tier == t) // max(1, len(summary))}" for t in TIERS
    )
    lines += ["", f"Tasks per tier: {counts}. {note}".rstrip()]
    return "\n".join(lines) + "\n"


def usage_table(records: Sequence[TaskRecord]) -> str:
    """What each method cost per tier: LLM calls (and cache hits), tokens and wall time."""
    lines = [
        "| method | tier | tasks | LLM calls | cached | tokens | wall time (s) | s per task |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for method in dict.fromkeys(r.method for r in records):
        for tier in TIERS:
            rows = [r for r in records if r.method == method and r.tier == tier]
            if rows:
                wall = sum(r.wall_time for r in rows)
                lines.append(
                    f"| {method} | {tier} | {len(rows)} | {sum(r.llm_calls for r in rows)} | "
                    f"{sum(r.llm_cached for r in rows)} | {sum(r.tokens for r in rows)} | "
                    f"{wall:.0f} | {wall / len(rows):.1f} |"
                )
    return "\n".join(lines) + "\n"


def sr_chart(records: Sequence[TaskRecord], path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    summary = summarize(records)
    methods = list(summary)
    width = 0.8 / max(1, len(methods))
    fig, ax = plt.subplots(figsize=(7, 3.5))
    for i, method in enumerate(methods):
        values = [summary[method].get(t, {}).get("sr", 0.0) for t in TIERS]
        ax.bar([x + i * width for x in range(len(TIERS))], values, width, label=method)
    ax.set_xticks(
        [x + width * (len(methods) - 1) / 2 for x in range(len(TIERS))],
        [TIER_TITLES[t] for t in TIERS],
    )
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("SR")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
