"""The pass planner: the chosen plugins' terms, ordered by their data flow and grouped into passes.

A term declares the particle fields it ``reads`` and what it changes (``Term.changes``: what it
writes, the field it is the rate of, a sum's target). The planner orders the ``sum`` and
``particle`` terms of one right-hand-side evaluation by these declarations alone, never by the
family a term comes from. For each field F:

1. the terms that change F for every particle come before those that change it for the wall
   particles only (a wall treatment overwrites the walls' pressure the equation of state gave
   every particle), and, within each of the two, a term that sets F without reading it comes
   before one that adjusts it (reads and writes it: a floor, a normalisation);
2. a term that reads F and does not change it comes after the term that sets F for every
   particle (a summation density before the EOS);
3. it also comes after the terms that adjust F or change it for the walls only (it sees F's final
   values), unless rules 1 and 2 put such a term after the reader: then the reader's value is
   that term's input (a Shepard sum of the summed density, then the density normalised by it;
   an EOS's pressure, then the walls' density from their extrapolated pressure). Sums over a wall
   particle's fluid neighbours (``wall_fluid`` and ``mirror_fluid`` pairs) read the fluid's values
   and are not held back by wall terms.

Pair terms read v as well (``vij``). A term with ``triggered_by`` joins the scheme only where
another term changes one of those fields on the walls, and runs after it. Terms the data flow
leaves unordered keep their families' rank (``Family.rank``), the slot's place and the term's
order in its plugin: the order in which contributions to one sum are added is part of a
floating-point result, so it is fixed. Where two terms of rule 3 each read what the other
changes (a smoothing length from the density, a wall density from the smoothing length), the
lower-ranked one goes first. A cycle (two terms each setting what the other reads, with nothing
to order them) is a config error naming the terms.

The ordered terms then form the fewest passes their data flow allows: a neighbour pass walks one
neighbour list and cannot read a field it sums (neighbours' new values exist only once it is
done); consecutive particle terms share one loop over particles. Every ``force`` term (and a
kernel correction's ``gradient`` term) runs in the one force pass that ends the evaluation, in
rank order. ``periodic`` terms are planned the same way into passes of their own.
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace

from .errors import ConfigError
from .plugin import Plugin, Term
from .registry import get_registry

PAIR_READS = ("v", "h")
"""Fields every pair term reads besides its declared ones: the relative velocity vij, and h through
the kernel W(r, h)."""
WALL_SUMS = ("wall_fluid", "mirror_fluid")


@dataclass
class BoundTerm:
    """A term as the generated module calls it: the slot it comes from and where it runs."""

    slot: str
    """The key of the chosen plugin in the scheme (a family's key, ``<key>.<k>`` for entry k of a
    family of cardinality ``many``)."""
    alias: str
    term: Term
    material: int | None = None
    """For a slot filled per material (the EOS, the energy equation), the material whose member
    this term is: it runs with ``params_<slot>_m<k>``, its member's tuple."""
    gate: tuple[int, ...] = ()
    """The materials whose particles i the term runs for (behind ``if material[i] == k or ...``);
    empty: every particle's."""
    rank: tuple[int, ...] = ()
    """The tie order: family rank, slot, member, term."""

    @property
    def name(self) -> str:
        """The slot as a Python name (the generated module's ``params_<name>``)."""
        return slot_name(self.slot)

    @property
    def params(self) -> str:
        """The passes' argument holding this term's run-time tuple."""
        return argument_name(self.slot, self.material)

    @property
    def on_walls(self) -> bool:
        """Whether the term sets its fields for the wall particles only."""
        return self.term.particles == "wall" or self.term.pairs in WALL_SUMS

    @property
    def reads(self) -> set[str]:
        pair = self.term.stage in ("sum", "force", "gradient")
        return {*self.term.reads, *(PAIR_READS if pair else ())}

    def describe(self) -> str:
        """One line of the generated module's plan: where the term comes from and its data flow."""
        func = self.term.python_function
        term = self.term
        if term.stage in ("force", "body"):
            effect = f"adds to {term.target}" + (f" (the rate of {term.rate_of})" if term.rate_of else "")
        elif term.stage == "gradient":
            effect = "corrects grad W"
        else:
            effect = ("sums " if term.stage == "sum" else "writes ") + ", ".join(term.writes or (term.target,))
        where = " (walls)" if self.on_walls else ""
        return f"{self.slot}: {func.__module__}.{func.__name__}{where}: reads {', '.join(term.reads) or '-'}; {effect}"


@dataclass
class PassPlan:
    """One compiled pass: a neighbour loop (``sum``, ``force``) or a loop over particles."""

    name: str
    """Name of the generated function."""
    kind: str
    terms: list[BoundTerm]
    targets: list[str] = field(default_factory=list)
    """Fields a sum pass writes (through scratch arrays, after the pass) or rates a force pass fills."""
    neighbours: str = "particles"
    """The neighbour list a sum pass walks: ``"particles"`` (the Verlet list) or ``"mirrors"`` (the
    fluid near each wall particle's mirror point, for ``mirror_fluid`` terms)."""
    inputs: list[str] = field(default_factory=list)
    """The arguments the generated pass takes before its outputs: the particle fields, neighbour
    list and run-time tuples its body uses (``params_<slot>``), set when its source is written."""


def slot_name(slot: str) -> str:
    return slot.replace(".", "_")


def argument_name(slot: str, material: int | None = None) -> str:
    """The passes' argument holding the run-time tuple of ``slot`` (of its member ``material``)."""
    name = f"params_{slot_name(slot)}"
    return name if material is None else f"{name}_m{material}"


def family_rank(plugin: Plugin) -> int:
    """The rank its family declares (``Family.rank``; the default rank for a family not declared)."""
    family = get_registry().families.get(plugin.family)
    return family.rank if family is not None else 1000


def slots_in_rank_order(plugins: Mapping[str, Plugin]) -> list[str]:
    """The scheme's slots, by their families' rank (then as the config lists them)."""
    order = {slot: k for k, slot in enumerate(plugins)}
    return sorted(plugins, key=lambda slot: (family_rank(plugins[slot]), order[slot]))


def bind_terms(plugins: Mapping[str, Plugin]) -> list[BoundTerm]:
    """Every chosen plugin's terms, bound to their slot, in rank order; a slot filled per material
    gives each member's terms, behind its material's gate."""
    bound: list[BoundTerm] = []
    for s, slot in enumerate(slots_in_rank_order(plugins)):
        plugin = plugins[slot]
        for k, term, material in _member_terms(plugin):
            prefix = slot_name(slot) if material is None else f"{slot_name(slot)}_m{material}"
            bound.append(BoundTerm(slot, f"{prefix}_{k}_{term.python_function.__name__}", term, material,
                                   gate=() if material is None else (material,),
                                   rank=(family_rank(plugin), s, material or 0, k)))
    bound = _triggered(bound)
    gates = _rate_gates(plugins)
    return [replace(bt, gate=gates.get(bt.term.target, ())) if not bt.gate else bt for bt in bound]


def _triggered(bound: list[BoundTerm]) -> list[BoundTerm]:
    """The terms without ``triggered_by``, and those with it whose fields another term changes on the walls."""
    wall_changes = set().union(*(bt.term.changes for bt in bound if bt.on_walls and not bt.term.triggered_by))
    return [bt for bt in bound if not bt.term.triggered_by or set(bt.term.triggered_by) & wall_changes]


def _member_terms(plugin: Plugin) -> list[tuple[int, Term, int | None]]:
    """(index, term, material) of a plugin's terms: a slot filled per material gives each
    member's terms with its material index, any other plugin its own with None."""
    members = plugin.members
    if len(members) == 1:
        return [(k, term, None) for k, term in enumerate(plugin.terms())]
    return [(k, term, m) for m, member in enumerate(members) for k, term in enumerate(member.terms())]


def _rate_gates(plugins: Mapping[str, Plugin]) -> dict[str, tuple[int, ...]]:
    """Rate target -> the materials that evolve its field, where a slot filled per material
    evolves it in some materials only (the energy equation): every term on that rate, whichever
    plugin brings it (viscous heating, heat conduction), runs for those materials' particles only."""
    gates = {}
    for plugin in plugins.values():
        members = plugin.members
        rates = {term.rate_of: term.target for member in members for term in member.terms() if term.rate_of}
        for evolved, target in rates.items():
            evolving = tuple(m for m, member in enumerate(members) if any(t.rate_of == evolved for t in member.terms()))
            if len(evolving) < len(members):
                gates[target] = evolving
    return gates


def _edges(terms: list[BoundTerm]) -> dict[int, set[int]]:
    """Term index -> the indices of the terms that must run before it (the rules of the module
    docstring). The order among the changers of a field, and a reader after the term that sets
    the field for every particle, are firm. Where that term reads what the reader sets, each needs
    the other: such a pair is a cycle unless firm relations order it. A reader after a term that
    adjusts the field or sets it for the walls only holds unless the relations already put that
    term after the reader (its input, then), or two such relations contradict each other: the
    lower-ranked term goes first then."""
    before: dict[int, set[int]] = {k: set() for k in range(len(terms))}
    mutual: list[tuple[int, int]] = []
    soft: list[tuple[int, int]] = []
    fields = set().union(*(bt.reads | bt.term.changes for bt in terms)) if terms else set()
    for f in sorted(fields):
        changers = [k for k, bt in enumerate(terms) if f in bt.term.changes]
        readers = [k for k, bt in enumerate(terms) if f in bt.reads and f not in bt.term.changes]

        def order(k: int, f: str = f) -> tuple[bool, bool]:
            return (terms[k].on_walls, f in terms[k].reads)

        for a in changers:
            for b in changers:
                if order(a) < order(b):
                    before[b].add(a)
            if f in terms[a].term.triggered_by:
                before[a] |= {b for b in changers if b != a and terms[b].on_walls and not terms[b].term.triggered_by}
        for r in readers:
            for c in changers:
                if terms[c].on_walls and terms[r].term.pairs in WALL_SUMS:
                    continue  # a sum over a wall's fluid neighbours reads the fluid's values
                if terms[c].on_walls or f in terms[c].reads:
                    soft.append((c, r))
                elif terms[c].reads & _produces(terms[r]):
                    mutual.append((c, r))
                else:
                    before[r].add(c)
    firm = {k: set(v) for k, v in before.items()}

    def forward_first(edge: tuple[int, int]) -> tuple[bool, tuple[int, ...], tuple[int, ...]]:
        c, r = edge
        return (terms[c].rank > terms[r].rank, terms[r].rank, terms[c].rank)

    for c, r in sorted(mutual, key=forward_first):
        if _reaches(firm, c, r):
            continue
        if _reaches(before, c, r):  # each sets what the other reads, and nothing says which goes first
            raise ConfigError("the chosen plugins' terms need each other's results in a cycle: "
                              f"{terms[c].describe()}, and {terms[r].describe()}")
        before[r].add(c)
    for c, r in sorted(soft, key=forward_first):
        if not _reaches(before, c, r):  # else r's value is c's input, or the ranks chose between the two
            before[r].add(c)
    return before


def _produces(bt: BoundTerm) -> set[str]:
    """The fields a term sets without reading them."""
    return bt.term.changes - bt.reads


def _reaches(before: dict[int, set[int]], start: int, goal: int) -> bool:
    """Whether ``goal`` must run before ``start`` (a path of 'before' relations from start to goal)."""
    seen, stack = set(), [start]
    while stack:
        k = stack.pop()
        if k == goal:
            return True
        if k not in seen:
            seen.add(k)
            stack.extend(before[k])
    return False


def order_terms(terms: list[BoundTerm]) -> list[BoundTerm]:
    """The sum and particle terms in an order their data flow allows: of the terms whose inputs
    are ready, one that can join the pass being built comes first (fewer passes), then the lowest rank."""
    before = _edges(terms)
    done: list[int] = []
    left = set(range(len(terms)))
    while left:
        ready = [k for k in left if not (before[k] & left)]
        if not ready:
            raise ConfigError("the chosen plugins' terms need each other's results in a cycle: "
                              + ", ".join(sorted(terms[k].describe() for k in left)))
        current = group_passes([terms[d] for d in done])[-1] if done else None
        pick = min(ready, key=lambda k: (not _joins(current, terms[k]), terms[k].rank))
        done.append(pick)
        left.remove(pick)
    return [terms[k] for k in done]


def _joins(current: PassPlan | None, bt: BoundTerm) -> bool:
    """Whether ``bt`` could run in the pass being built (``current``)."""
    if current is None or current.kind != bt.term.stage or current.neighbours != _neighbours(bt):
        return False
    return bt.term.stage != "sum" or not (bt.reads & set(current.targets))


def _neighbours(bt: BoundTerm) -> str:
    return "mirrors" if bt.term.pairs == "mirror_fluid" else "particles"


def group_passes(terms: list[BoundTerm], prefix: str = "") -> list[PassPlan]:
    """Group ordered sum and particle terms into the fewest passes: a term joins the pass before
    it when that pass is of its kind and walks the same neighbour list, except a sum term reading a
    field the pass sums, which starts a new neighbour pass. Particle terms run in order for each
    particle, so a later one sees what an earlier one wrote."""
    passes: list[PassPlan] = []
    for bt in terms:
        stage = bt.term.stage
        last = passes[-1] if passes else None
        if (last is None or last.kind != stage or last.neighbours != _neighbours(bt)
                or (stage == "sum" and bt.reads & set(last.targets))):
            last = PassPlan(f"{prefix}pass_{len(passes) + 1}_{stage}", stage, [], neighbours=_neighbours(bt))
            passes.append(last)
        last.terms.append(bt)
        if stage == "sum" and bt.term.target not in last.targets:
            last.targets.append(bt.term.target)
    return passes


def plan(terms: list[BoundTerm]) -> tuple[list[PassPlan], dict[str, list[PassPlan]]]:
    """The evaluation's passes (ending with the force pass) and each slot's periodic passes."""
    evaluation = [bt for bt in terms if bt.term.schedule == "evaluation"]
    force = [bt for bt in evaluation if bt.term.stage in ("force", "gradient", "body")]
    if sum(bt.term.stage == "gradient" for bt in force) > 1:
        raise ValueError("more than one plugin corrects the kernel gradient")
    passes = group_passes(order_terms([bt for bt in evaluation if bt.term.stage in ("sum", "particle")]))
    # the force pass's targets: every rate it fills besides dv (the vector dx included)
    targets = sorted({bt.term.target for bt in force if bt.term.target not in ("", "dv")})
    passes.append(PassPlan("force_pass", "force", sorted(force, key=lambda bt: bt.rank), targets))
    periodic: dict[str, list[BoundTerm]] = {}
    for bt in terms:
        if bt.term.schedule == "periodic":
            periodic.setdefault(bt.slot, []).append(bt)
    return passes, {slot: group_passes(order_terms(bts), f"{slot_name(slot)}_") for slot, bts in periodic.items()}
