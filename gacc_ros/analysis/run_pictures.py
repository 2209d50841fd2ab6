"""Pictures of one run: its fitness per generation (`gacc demo`'s fitness.png), CONE's metrics
per generation (`gacc study`'s cone_metrics.png, 2.3), and the arena of a lifetime recorded in
its bag (`gacc demo`'s arena.png)."""

from __future__ import annotations

from pathlib import Path

from gacc_ros.errors import ConfigError
from gacc_ros.io.atomic import write_atomic


def metrics_figure(logs: dict[str, list[dict]], path: Path) -> None:
    """CONE's metrics per generation of each named log (world_study.metric_log): the fittest
    team, the SDM's and GDM's similar pairs with their thresholds, the inter-population children."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 4, figsize=(16, 3.6))
    for name, rows in logs.items():
        g = [r["generation"] for r in rows]
        for ax, key in zip(axes, ("best", "sdm_similar", "gdm_similar", "inter")):
            ax.plot(g, [r[key] if r[key] is not None else float("nan") for r in rows], label=name)
        axes[1].plot(g, [r["sst"] for r in rows], ":", color=axes[1].lines[-1].get_color())
        axes[2].plot(g, [r["gst"] for r in rows], ":", color=axes[2].lines[-1].get_color())
    titles = ("the fittest team of each generation",
              "specialization distance metric (SDM, 2.3):\nsimilar population pairs (solid), threshold SST (dotted)",
              "genotype distance metric (GDM, 2.3):\nsimilar population pairs (solid), threshold GST (dotted)",
              "children bred between populations")
    ylabels = ("blocks placed per epoch", "share of pairs; threshold", "share of pairs; threshold", "children")
    for ax, title, ylabel in zip(axes, titles, ylabels):
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("generation")
        ax.set_ylabel(ylabel, fontsize=9)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    write_atomic(path, lambda fh: fig.savefig(fh, format="png"))
    plt.close(fig)


def fitness_figure(log_path: Path, png: Path, env: str, method: str = "CONE") -> None:
    """The fittest and the mean team of each generation (a run's generations.jsonl), the run's
    fittest marked, against the most a team can place in `env`."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from gacc_ros.evolution.rundir import read_log
    from gacc_ros.task import capacity

    rows = read_log(Path(log_path))
    gens = [r["generation"] for r in rows]
    fig, ax = plt.subplots(figsize=(6, 3.5), dpi=100)
    ax.plot(gens, [r["best"] for r in rows], "o-", label="the generation's fittest team")
    ax.plot(gens, [r["mean"] for r in rows], "s--", label="the generation's mean team")
    top = max(rows, key=lambda r: r["best"])  # the first of equals: where the run's fittest team was found
    ax.plot([top["generation"]], [top["best"]], "*", color="k", ms=12, label="the run's fittest (arena.png)")
    ax.set_xlabel("generation")
    ax.xaxis.set_major_locator(plt.MaxNLocator(integer=True))
    ax.set_ylabel("blocks placed per epoch")
    most, _ = capacity.max_placeable(env)
    ax.axhline(most, color="k", ls=":", lw=1, label=f"most a team can place ({most})")
    ax.set_ylim(0, most * 1.08)
    ax.set_title(f"{method} on environment {env}")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(png)
    plt.close(fig)


def recorded_state(bag: Path, generation: int) -> tuple[dict, float]:
    """The last world state of the lifetime recorded in generation `generation`, and its fitness."""
    from gacc_ros.analysis.render import world_state_from_msg
    from gacc_ros.interface.topics import LIFETIME, STATE
    from gacc_ros.io.bag_reader import read_messages

    last, chosen = {}, None
    for topic, _, _, msg in read_messages(bag, topics=[STATE, LIFETIME]):
        if topic == STATE:
            last[msg.seed] = msg
        elif int(msg.generation) == generation:
            chosen = msg
    if chosen is None:
        raise ConfigError(f"{bag}: no lifetime recorded in generation {generation}")
    return world_state_from_msg(last[chosen.seed]), float(chosen.fitness)


def arena_title(found: int, fitness: float, placed: float) -> str:
    """arena.png's title: the run's fittest team (the generation that found it) in one recorded lifetime."""
    return (f"the run's fittest team (found in generation {found}, {fitness:.2f} blocks per epoch there): "
            f"a recorded lifetime of it, {placed:g} placed")


def arena_figure(bag: Path, png: Path, generation: int, found: int, fitness: float, assembly_rule) -> None:
    """arena.png: the last world state of the lifetime the bag recorded in `generation` (the run's
    last, whose fittest team so far is the run's), titled with the generation that found it."""
    from gacc_ros.analysis.render import render_png

    state, placed = recorded_state(bag, generation)
    state["assembly_rule"] = assembly_rule  # how the structure panel reads the bag's structures
    render_png(state, png, title=arena_title(found, fitness, placed))
