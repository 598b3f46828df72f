"""The benchmark report: DIR/report.html from the files `imr bench --out DIR` writes
(records.jsonl, sr.png): the summary in the layout of the paper's Table I (with the
paper's published rows beside ours), the SR chart inline, each failed task's reason with a
link to its run report, and every task's scores."""

from __future__ import annotations

from pathlib import Path

from pydantic import ValidationError

from imr.bench.report import METRICS, PAPER_TABLE_I, TIER_TITLES, TIERS, sr_chart, summarize
from imr.bench.runner import TaskRecord
from imr.files import read_text
from imr.report.htmlkit import data_uri, esc, missing, page, section, table

SECTIONS = (("summary", "Summary"), ("chart", "SR chart"), ("failures", "Failures"),
            ("tasks", "Tasks"))  # fmt: skip
METRIC_NAMES = {"oc": "OC", "se": "SE", "exe": "Exe", "gcr": "GCR", "sr": "SR"}


def read_records(out_dir: Path) -> tuple[list[TaskRecord], list[str]]:
    records: list[TaskRecord] = []
    problems: list[str] = []
    path = out_dir / "records.jsonl"
    lines = read_text(path, "records file").splitlines() if path.is_file() else []
    for n, line in enumerate(lines, 1):
        if line.strip():
            try:
                records.append(TaskRecord.model_validate_json(line))
            except ValidationError as exc:
                problems.append(f"records.jsonl line {n}: {exc.error_count()} errors")
    return records, problems


PaperRows = dict[str, tuple[tuple[float, ...], ...]]


def build_bench_report(out_dir: Path, paper: PaperRows | None = None, table: str = "I") -> Path:
    """Write out_dir/report.html from out_dir/records.jsonl (and sr.png, drawn if missing).
    `paper` and `table`: the paper's published rows shown beside ours (default: Table I;
    pass PAPER_TABLE_II and "II" for the ablations)."""
    paper = PAPER_TABLE_I if paper is None else paper
    out_dir = Path(out_dir)
    records, problems = read_records(out_dir)
    chart = out_dir / "sr.png"
    if records and not chart.exists():
        sr_chart(records, chart)
    body = [
        _verdict(records, problems),
        section(
            "summary",
            f"Summary (the layout of the paper's Table {table})",
            _summary(records, paper, table),
        ),
        section("chart", "Success rate by tier", _chart(chart, bool(records))),
        section("failures", "Failures", _failures(records, out_dir)),
        section("tasks", "Tasks", _tasks(records, out_dir)),
    ]
    path = out_dir / "report.html"
    path.write_text(page("IMR-Bench report", SECTIONS, "\n".join(body), script=False), "utf-8")
    return path


def _verdict(records: list[TaskRecord], problems: list[str]) -> str:
    ok = sum(1 for r in records if r.sr >= 1)
    methods = ", ".join(dict.fromkeys(r.method for r in records)) or "none"
    text = f"{ok}/{len(records)} task runs succeeded (methods: {methods})."
    extra = "".join(f"<li>{esc(p)}</li>" for p in problems)
    klass = "good" if records and ok == len(records) else "bad"
    return f'<div id="verdict" class="{klass}">{esc(text)}</div>' + (
        f'<ul class="problems">{extra}</ul>' if extra else ""
    )


def _summary(records: list[TaskRecord], paper: PaperRows, table: str) -> str:
    if not records:
        return missing("No records.jsonl: no task was run.")
    tiers = "".join(f'<th colspan="{len(METRICS)}">{esc(TIER_TITLES[t])}</th>' for t in TIERS)
    metrics = "".join(f"<th>{METRIC_NAMES[m]}</th>" for _ in TIERS for m in METRICS)
    rows = []
    for method, by_tier in summarize(records).items():
        cells = "".join(
            f"<td>{by_tier[t][m]:.2f}</td>" if t in by_tier else "<td>-</td>"
            for t in TIERS
            for m in METRICS
        )
        rows.append(f'<tr class="ours"><th><b>{esc(method)}</b> (ours)</th>{cells}</tr>')
    for label, figures in paper.items():
        cells = "".join(f"<td>{v:.2f}</td>" for tier in figures for v in tier)
        rows.append(f'<tr class="paper"><th>{esc(label)} (paper\'s figures)</th>{cells}</tr>')
    counts = ", ".join(
        f"{TIER_TITLES[t]}: {len({r.task for r in records if r.tier == t})}" for t in TIERS
    )
    return (
        f'<table class="table-i"><thead><tr><th rowspan="2">method</th>{tiers}</tr>'
        f"<tr>{metrics}</tr></thead><tbody>{''.join(rows)}</tbody></table>"
        f'<p class="muted">Tasks per tier: {esc(counts)}. Our rows are means over the tasks run; '
        f"the paper's rows are its published figures (IMR-LLM, Table {table}), for comparison.</p>"
    )


def _chart(chart: Path, any_records: bool) -> str:
    if not chart.is_file():
        return missing("No SR chart: no task was run." if not any_records else "No sr.png.")
    return f'<img id="sr-chart" alt="SR by tier and method" src="{data_uri(chart)}">'


def _link(record: TaskRecord, out_dir: Path) -> str:
    if record.run_dir is None:
        return '<span class="muted">no run files</span>'
    report = f"{record.run_dir}/report.html"
    if not (out_dir / report).is_file():
        return f'<span class="muted">{esc(report)} missing</span>'
    return f'<a class="run-report" href="{esc(report)}">run report</a>'


def _failures(records: list[TaskRecord], out_dir: Path) -> str:
    failed = [r for r in records if r.sr < 1]
    if not records:
        return missing("No records.")
    if not failed:
        return "<p>Every task run succeeded (SR 1).</p>"
    items = "".join(
        f'<li class="failure" data-task="{esc(r.task)}" data-method="{esc(r.method)}">'
        f"<b>{esc(r.method)} · {esc(r.task)}</b> ({esc(r.tier)}): "
        f'<span class="reason">{esc(r.reason or "SR below 1")}</span> {_link(r, out_dir)}</li>'
        for r in failed
    )
    return f'<ul class="failures">{items}</ul>'


def _tasks(records: list[TaskRecord], out_dir: Path) -> str:
    if not records:
        return missing("No records.")
    header = ("method", "task", "tier", *(METRIC_NAMES[m] for m in METRICS), "makespan",
              "optimal", "operations", "LLM calls", "tokens", "seconds", "report")  # fmt: skip
    rows = [
        [esc(r.method), esc(r.task), esc(r.tier),
         *(f'<span class="{"good-cell" if getattr(r, m) >= 1 else "bad-cell"}">'
           f"{getattr(r, m):.2f}</span>" for m in METRICS),
         esc(r.makespan if r.makespan is not None else "-"), esc(r.gt_makespan),
         f"{r.operations}/{r.gt_operations}", esc(r.llm_calls), esc(r.tokens),
         f"{r.wall_time:.2f}", _link(r, out_dir)]
        for r in records
    ]  # fmt: skip
    return table(header, rows, "tasks", raw=True)
