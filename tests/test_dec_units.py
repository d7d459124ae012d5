"""Unit tests of the DEC reasoner's stages: domain, checker, grounder, completion, CNF,
model listing.  Every test asserts exact values."""

from __future__ import annotations

import itertools
import shutil
import subprocess
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as hs
from pysat.solvers import Solver

from seecer.dec import ir
from seecer.dec.check import build_domain
from seecer.dec.cnf import CnfBuilder, Node, mk_and, mk_or, neg
from seecer.dec.domain import Domain
from seecer.dec.encode import encode
from seecer.dec.errors import DecSemanticError
from seecer.dec.ground import AtomPool, Grounder
from seecer.dec.loader import FOUNDATIONS_DIR
from seecer.dec.model import DecModel, listing_lines, normal_diff
from seecer.dec.parser import parse_file, parse_text
from seecer.dec.reasoner import load_domain, run
from seecer.dec.solve import enumerate_models
from seecer.report.json import model as model_json

# ---------------------------------------------------------------- helpers

_FOUNDATIONS = None


def foundations() -> list:
    global _FOUNDATIONS
    if _FOUNDATIONS is None:
        _FOUNDATIONS = list(parse_file(FOUNDATIONS_DIR / "Root.e").statements) + list(
            parse_file(FOUNDATIONS_DIR / "EC.e").statements
        )
    return _FOUNDATIONS


def domain_of(text: str, with_ec: bool = True) -> Domain:
    """A Domain from text (Root.e and EC.e prepended, as `load` would)."""
    statements = foundations() if with_ec else []
    return build_domain([*statements, *parse_text(text, "t.e").statements], ["t.e"])


def grounder(dom: Domain) -> Grounder:
    return Grounder(dom, AtomPool())


def instances(g: Grounder, sentence) -> list:
    out: list = []
    g.ground_sentence(sentence.formula, out.append)
    return out


def lit(g: Grounder, pred: str, *args) -> int:
    """The SAT variable of a ground atom (which must already exist)."""
    return g.pool.ids[(pred, tuple(args))]


def holds(pred_args: tuple, t: int) -> tuple:
    return ("HoldsAt", (pred_args, t))


# ---------------------------------------------------------------- sorts and domains

SORTS = """\
sort agent
sort person: agent
sort robot: agent
sort room
sort level: integer
range level 1 3
person Ann
robot R2
agent Gen
room R1, Rm2
fluent At(agent,room)
fluent Alive
fluent On()
event Go(agent)
predicate P(agent)
range time 0 2
range offset 1 1
"""


@pytest.fixture(scope="module")
def sorts_dom() -> Domain:
    return domain_of(SORTS)


def test_subsort_constants_belong_to_supersort(sorts_dom):
    assert sorts_dom.domain("agent") == ("Ann", "R2", "Gen")
    assert sorts_dom.domain("person") == ("Ann",)
    assert sorts_dom.domain("robot") == ("R2",)
    assert sorts_dom.domain("room") == ("R1", "Rm2")
    assert sorts_dom.subsorts("agent") == ["agent", "person", "robot"]
    assert sorts_dom.supersorts("person") == frozenset({"person", "agent"})


def test_integer_ranges(sorts_dom):
    assert sorts_dom.domain("level") == (1, 2, 3)
    assert sorts_dom.domain("time") == (0, 1, 2)
    assert sorts_dom.domain("offset") == (1,)
    assert sorts_dom.time_range() == (0, 2)
    assert sorts_dom.is_integer_sort("level")
    assert not sorts_dom.is_integer_sort("agent")


def test_integer_sort_without_range_has_no_domain():
    dom = domain_of("sort level: integer\nrange time 0 1\n")
    with pytest.raises(DecSemanticError, match="missing range for integer sort 'level'"):
        dom.domain("level")


def test_reified_sort_domains(sorts_dom):
    assert sorts_dom.domain("fluent") == (
        ("At", "Ann", "R1"),
        ("At", "Ann", "Rm2"),
        ("At", "R2", "R1"),
        ("At", "R2", "Rm2"),
        ("At", "Gen", "R1"),
        ("At", "Gen", "Rm2"),
        ("Alive",),
        ("On",),
    )
    assert sorts_dom.domain("event") == (("Go", "Ann"), ("Go", "R2"), ("Go", "Gen"))


def test_two_by_two_fluent_terms():
    dom = domain_of(
        "sort agent\nsort room\nagent A1, A2\nroom R1, R2\nfluent At(agent,room)\nrange time 0 1\n"
    )
    assert dom.domain("fluent") == (
        ("At", "A1", "R1"),
        ("At", "A1", "R2"),
        ("At", "A2", "R1"),
        ("At", "A2", "R2"),
    )


def test_user_reified_sort_with_subsort_constructors():
    dom = domain_of(
        "sort agent\nagent A\nreified sort belief\nreified sort strong: belief\n"
        "belief BAwake(agent)\nstrong SAwake(agent), SNone\nrange time 0 1\n"
    )
    assert dom.domain("belief") == (("BAwake", "A"), ("SAwake", "A"), ("SNone",))
    assert dom.domain("strong") == (("SAwake", "A"), ("SNone",))
    assert dom.symbols["BAwake"].kind == "ctor"
    assert dom.symbols["BAwake"].sort == "belief"


def test_in_sort(sorts_dom):
    d = sorts_dom
    assert d.in_sort("Ann", "agent") is True
    assert d.in_sort("Ann", "person") is True
    assert d.in_sort("Gen", "person") is False
    assert d.in_sort("R1", "agent") is False
    assert d.in_sort(3, "level") is True
    assert d.in_sort(4, "level") is False
    assert d.in_sort(0, "level") is False
    assert d.in_sort(-100, "integer") is True
    assert d.in_sort(1, "agent") is False
    assert d.in_sort("Ann", "integer") is False
    assert d.in_sort(("Alive",), "fluent") is True
    assert d.in_sort(("Go", "Ann"), "fluent") is False
    assert d.in_sort(("Go", "Ann"), "event") is True
    assert d.in_sort("Nobody", "agent") is False


def test_sort_redeclared_with_second_parent():
    dom = domain_of("sort car\nsort boat\nsort amphibian: car\nsort amphibian: boat\n")
    assert dom.sorts["amphibian"].parents == ["car", "boat"]
    assert dom.is_subsort("amphibian", "car") and dom.is_subsort("amphibian", "boat")


def test_same_redeclarations_are_allowed():
    dom = domain_of(
        "sort agent\nsort agent\nagent A\nagent A\nfluent F(agent)\nfluent F(agent)\n"
        "range time 0 1\n"
    )
    assert dom.constants == {"A": "agent"}
    assert dom.domain("fluent") == (("F", "A"),)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("sort agent\nfluent F(agent)\nevent F(agent)\n", "'F' redeclared differently"),
        ("sort a\nsort b\na C\nb C\n", "constant 'C' already declared with sort 'a'"),
        ("sort a\na C\nfluent C\n", "'C' is already a constant"),
        ("sort a\nfluent C\na C\n", "'C' is already declared as a symbol"),
        ("sort a\nsort b: a\nsort a: b\n", "is its own supersort"),
        ("range time 2 1\n", "empty range"),
    ],
)
def test_redeclaration_errors(text, message):
    with pytest.raises(DecSemanticError, match=message) as info:
        domain_of(text)
    assert info.value.span is not None and info.value.span.file == "t.e"


def test_time_range_missing_raises():
    dom = domain_of("sort agent\n")
    with pytest.raises(DecSemanticError, match="missing range for sort 'time'"):
        dom.time_range()


# ---------------------------------------------------------------- checker


def test_zero_ary_fluent_with_and_without_parentheses():
    dom = domain_of("fluent Alive\nHoldsAt(Alive, 0).\nHoldsAt(Alive(), 1).\nrange time 0 1\n")
    a, b = (s.formula for s in dom.sentences)
    assert a == ir.FAtom("HoldsAt", (ir.TCtor("Alive", (), "fluent"), ir.TConst(0, "integer")))
    assert b == ir.FAtom("HoldsAt", (ir.TCtor("Alive", (), "fluent"), ir.TConst(1, "integer")))


def test_bare_name_resolves_to_constant():
    dom = domain_of("sort agent\nagent Alive\npredicate P(agent)\nP(Alive).\n")
    (s,) = dom.sentences
    assert s.formula == ir.FAtom("P", (ir.TConst("Alive", "agent"),))


def test_zero_ary_function_as_bare_name():
    dom = domain_of("function Limit: integer\nLimit = 4.\n[time] time < Limit -> time = 0.\n")
    assert dom.function_tables == {"Limit": {(): 4}}
    (s,) = dom.sentences
    cmp = s.formula.body.left
    assert cmp == ir.FCmp("<", ir.TVar("time", "time"), ir.TFunc("Limit", (), "integer"))


def test_function_tables_recorded_and_not_kept():
    dom = domain_of(
        "sort agent\nagent Ann, Bob\nfunction Cost(agent): integer\n"
        "Cost(Ann)=3.\n5 = Cost(Bob).\npredicate P(agent)\nP(Ann).\n"
    )
    assert dom.function_tables == {"Cost": {("Ann",): 3, ("Bob",): 5}}
    assert [s.formula for s in dom.sentences] == [ir.FAtom("P", (ir.TConst("Ann", "agent"),))]


def test_function_table_with_negative_and_constant_values():
    dom = domain_of(
        "sort agent\nsort room\nagent Ann\nroom K, L\nfunction Home(agent): room\n"
        "function Debt(agent): integer\nHome(Ann) = L.\nDebt(Ann) = -2.\n"
    )
    assert dom.function_tables == {"Home": {("Ann",): "L"}, "Debt": {("Ann",): -2}}
    assert dom.sentences == []


def test_function_equation_with_variable_is_a_sentence():
    dom = domain_of(
        "sort agent\nagent Ann\nfunction Cost(agent): integer\n[agent] Cost(agent) = 1.\n"
    )
    assert dom.function_tables == {}
    assert len(dom.sentences) == 1


def test_ignore_drops_sentences():
    dom = domain_of(
        "sort agent\nagent A\npredicate P(agent)\npredicate Q(agent)\nfluent F(agent)\n"
        "ignore P, F\nP(A).\n[agent] Q(agent) -> P(agent).\nHoldsAt(F(A), 0).\nQ(A).\n"
        "range time 0 1\n"
    )
    assert [s.formula for s in dom.sentences] == [ir.FAtom("Q", (ir.TConst("A", "agent"),))]
    assert dom.ignore == {"P", "F"}


def test_quantifier_variable_sorts_strip_digits():
    dom = domain_of(
        "sort agent\nagent A\npredicate R(agent,agent)\n[agent1, agent2] R(agent1, agent2).\n"
    )
    (s,) = dom.sentences
    assert s.formula.variables == (("agent1", "agent"), ("agent2", "agent"))


def test_properties_are_kept_apart():
    dom = domain_of("fluent F\nHoldsAt(F,0).\ngoal Reach: HoldsAt(F, End).\nrange time 0 3\n")
    assert len(dom.sentences) == 1
    (p,) = dom.properties
    assert (p.kind, p.name) == ("goal", "Reach")
    assert p.formula.args[1] == ir.TEnd("time")


# ---------------------------------------------------------------- grounding

GROUND = """\
sort agent
agent A, B
fluent F
fluent G
predicate P(agent)
predicate Q(integer)
sort level: integer
range level 1 3
range time 0 2
range offset 1 1
"""


def ground_one(text: str):
    """Ground the only sentence (or the goal property) of GROUND + text."""
    dom = domain_of(GROUND + text)
    g = grounder(dom)
    (s,) = dom.sentences or dom.properties
    return g, instances(g, s)


def test_out_of_range_instances_are_dropped():
    g, out = ground_one("[time] HoldsAt(F,time) -> HoldsAt(G,time+1).\n")
    assert len(out) == 2
    f0, g1 = lit(g, "HoldsAt", ("F",), 0), lit(g, "HoldsAt", ("G",), 1)
    f1, g2 = lit(g, "HoldsAt", ("F",), 1), lit(g, "HoldsAt", ("G",), 2)
    assert out == [mk_or([-f0, g1]), mk_or([-f1, g2])]
    assert ("HoldsAt", (("G",), 3)) not in g.pool.ids


def test_happens_at_last_timepoint_is_dropped():
    g, out = ground_one("[time] HoldsAt(F,time) -> !HoldsAt(G,time).\n")
    assert len(out) == 3
    dom = domain_of(GROUND + "event E\n[time] Happens(E,time) -> HoldsAt(F,time).\n")
    g = grounder(dom)
    out = instances(g, dom.sentences[0])
    assert len(out) == 2
    assert ("Happens", (("E",), 2)) not in g.pool.ids


def test_false_antecedent_prunes_everything():
    g, out = ground_one("[level] level > 5 -> P(A).\n")
    assert out == []
    g, out = ground_one("[agent, level] level > 5 -> P(agent).\n")
    assert out == []
    assert g.pool.top == 0  # the comparison is bound first: no atom P(agent) is ever made


def test_comparison_pruning_keeps_only_matching_instances():
    g, out = ground_one("[agent, level] level = 2 & agent != B -> P(agent).\n")
    assert out == [lit(g, "P", "A")]
    assert g.pool.top == 1


def test_true_consequent_prunes_instance():
    g, out = ground_one("[level] P(A) -> level >= 1.\n")
    assert out == []


def test_existential_expansion():
    g, out = ground_one("{agent} P(agent).\n")
    (inst,) = out
    assert isinstance(inst, Node) and inst.op == "or"
    assert set(inst.kids) == {lit(g, "P", "A"), lit(g, "P", "B")}


def test_existential_with_deciding_comparison():
    g, out = ground_one("{agent} agent = B & P(agent).\n")
    assert out == [lit(g, "P", "B")]
    assert ("P", ("A",)) not in g.pool.ids


def test_existential_inside_universal():
    g, out = ground_one("[level] {agent} level = 1 & P(agent).\n")
    # level 2 and 3 make the existential false: the universal is then false.
    assert out == [mk_or([lit(g, "P", "A"), lit(g, "P", "B")]), False, False]


def test_negated_universal_is_existential():
    g, out = ground_one("!([agent] P(agent)).\n")
    (inst,) = out
    assert inst == mk_or([-lit(g, "P", "A"), -lit(g, "P", "B")])


def test_compile_both_polarities():
    dom = domain_of(GROUND + "[agent] P(agent) & HoldsAt(F, 0).\n")
    g = grounder(dom)
    f = dom.sentences[0].formula
    pos = g.compile(f, True)({})
    negf = g.compile(f, False)({})
    assert negf is neg(pos)
    pa, pb, f0 = lit(g, "P", "A"), lit(g, "P", "B"), lit(g, "HoldsAt", ("F",), 0)
    assert pos is mk_and([pa, pb, f0])


@pytest.mark.parametrize(
    ("expr", "value"),
    [
        ("7 / 2", 3),
        ("-7 / 2", -3),
        ("7 / -2", -3),
        ("-7 / -2", 3),
        ("7 % 2", 1),
        ("-7 % 2", -1),
        ("7 % -2", 1),
        ("-7 % -2", -1),
        ("2 * 3 - 10", -4),
        ("1 + 2 * 3", 7),
        ("(1 + 2) * 3", 9),
        ("10 - 3 - 2", 5),
        ("12 / 3 / 2", 2),
        ("-(2 + 3)", -5),
    ],
)
def test_arithmetic_semantics(expr, value):
    g, out = ground_one(f"Q({expr}).\n")
    assert out == [lit(g, "Q", value)]
    assert g.pool.keys[1:] == [("Q", (value,))]


def test_division_by_zero_drops_instance():
    g, out = ground_one("[level] Q(6 / (level - 2)).\n")
    assert out == [lit(g, "Q", -6), lit(g, "Q", 6)]
    g, out = ground_one("[level] Q(6 % (level - 2)).\n")
    assert out == [lit(g, "Q", 0), lit(g, "Q", 0)]  # 6 % -1 and 6 % 1


def test_constant_comparisons_ground_to_constants():
    g, out = ground_one("-7 / 2 = -3.\n")
    assert out == [True]
    g, out = ground_one("-7 / 2 = -4.\n")
    assert out == [False]


def test_end_is_the_last_timepoint():
    dom = domain_of(GROUND + "goal Reach: HoldsAt(F, End) & HoldsAt(G, End - 1).\n")
    g = grounder(dom)
    (p,) = dom.properties
    value = g.compile(p.formula, True)({})
    assert value is mk_and([lit(g, "HoldsAt", ("F",), 2), lit(g, "HoldsAt", ("G",), 1)])
    assert g.compile_term(ir.TEnd())({}) == 2


def test_function_value_in_grounding():
    dom = domain_of(
        GROUND + "function Cost(agent): integer\nCost(A) = 2.\nCost(B) = 3.\n"
        "[agent] Q(Cost(agent) * 10).\n"
    )
    g = grounder(dom)
    assert instances(g, dom.sentences[0]) == [lit(g, "Q", 20), lit(g, "Q", 30)]


def test_function_out_of_sort_value_drops_instance():
    dom = domain_of(
        GROUND + "function Lv(agent): integer\nLv(A) = 2.\nLv(B) = 9.\n"
        "predicate R(level)\n[agent] R(Lv(agent)).\n"
    )
    g = grounder(dom)
    assert instances(g, dom.sentences[0]) == [lit(g, "R", 2)]


def test_function_without_value_raises_located_error():
    dom = domain_of(
        GROUND + "function Cost(agent): integer\nCost(A) = 2.\n[agent] Q(Cost(agent)).\n"
    )
    g = grounder(dom)
    with pytest.raises(DecSemanticError, match=r"function Cost has no value for \(B\)") as info:
        instances(g, dom.sentences[0])
    span = info.value.span
    assert (span.file, span.line, span.column) == ("t.e", GROUND.count("\n") + 3, 11)


def test_subsort_variable_in_supersort_position():
    dom = domain_of(
        "sort agent\nsort person: agent\nperson Ann\nagent Bot\npredicate P(person)\n"
        "predicate T(agent)\n[agent] T(agent) -> P(agent).\nrange time 0 1\n"
    )
    g = grounder(dom)
    out = instances(g, dom.sentences[0])
    # Only Ann is a person: the Bot instance drops out.
    assert out == [mk_or([-lit(g, "T", "Ann"), lit(g, "P", "Ann")])]


# ---------------------------------------------------------------- completion

EVENTS = """\
event E1
event E2
fluent F
[time] Initiates(E1,F,time).
!HoldsAt(F,0).
range time 0 2
range offset 1 1
"""


def happens(model: DecModel, event: str, t: int) -> bool | None:
    return model.values.get(("Happens", ((event,), t)))


def test_completion_makes_unlisted_events_false():
    r = run(domain_of(EVENTS + "Happens(E1,0).\ncompletion Happens\n"), 0)
    assert r.count == 1 and r.exhausted
    (m,) = r.models
    assert happens(m, "E1", 0) is True
    for ev, t in [("E1", 1), ("E1", 2), ("E2", 0), ("E2", 1), ("E2", 2)]:
        assert happens(m, ev, t) is False, (ev, t)
    assert [m.holds(("F",), t) for t in range(3)] == [False, True, True]


def test_without_completion_events_are_free():
    r = run(domain_of(EVENTS + "Delta: Happens(E1,0).\n"), 0)
    assert r.count == 2
    assert sorted(happens(m, "E1", 1) for m in r.models) == [False, True]


def test_labelled_completion():
    r = run(domain_of(EVENTS + "Delta: Happens(E1,0).\ncompletion Delta Happens\n"), 0)
    assert r.count == 1
    assert happens(r.models[0], "E1", 0) is True
    assert happens(r.models[0], "E1", 1) is False


def test_label_restricts_completion_to_labelled_sentences():
    # The unlabelled sentence is only a constraint under `completion Delta Happens`:
    # Happens(E1,1) is not among the Delta definitions, so it must be false: no model.
    text = EVENTS + "Delta: Happens(E1,0).\nHappens(E1,1).\n"
    r = run(domain_of(text + "completion Delta Happens\n"), 0)
    assert r.count == 0
    # Unlabelled completion uses every sentence: both occurrences are defined.
    r = run(domain_of(text + "completion Happens\n"), 0)
    assert r.count == 1
    assert happens(r.models[0], "E1", 1) is True
    assert happens(r.models[0], "E1", 0) is True


def test_other_label_is_not_in_the_completion():
    text = EVENTS + "Delta: Happens(E1,0).\nGamma: Happens(E2,0).\ncompletion Delta Happens\n"
    assert run(domain_of(text), 0).count == 0


def test_unlabelled_completion_of_undefined_predicate_makes_it_false():
    r = run(domain_of(EVENTS + "completion Happens\n"), 0)
    # No clause has a Happens atom positive: every one is false (EEncodeCompletion's
    # `!p`), exactly as for a labelled completion.
    assert r.count == 1
    m = r.models[0]
    assert not any(happens(m, e, t) for e in ("E1", "E2") for t in range(3))


def test_labelled_completion_without_definitions_makes_all_false():
    r = run(domain_of(EVENTS + "completion Delta Happens\n"), 0)
    assert r.count == 1
    m = r.models[0]
    assert not any(happens(m, e, t) for e in ("E1", "E2") for t in range(3))


TRIGGER = """\
event E
fluent F
fluent G
[time] HoldsAt(F,time) -> Happens(E,time).
[time] Initiates(E,G,time).
!HoldsAt(G,0).
completion Happens
range time 0 2
range offset 1 1
"""


def test_trigger_axiom_completion_gives_equivalence():
    r = run(domain_of(TRIGGER), 0)
    assert r.count == 2 and r.exhausted
    seen = set()
    for m in r.models:
        f0 = m.holds(("F",), 0)
        seen.add(f0)
        for t in (0, 1):
            assert happens(m, "E", t) is m.holds(("F",), t)
        assert happens(m, "E", 2) is False
        assert m.holds(("G",), 1) is f0
    assert seen == {False, True}


def test_trigger_axiom_by_assumptions():
    enc = encode(domain_of(TRIGGER))
    ids = enc.pool.ids
    f1 = ids[holds(("F",), 1)]
    e1 = ids[("Happens", (("E",), 1))]
    with Solver(name="minisat22", bootstrap_with=enc.clauses) as s:
        assert s.solve(assumptions=[f1, e1])
        assert s.solve(assumptions=[-f1, -e1])
        assert not s.solve(assumptions=[f1, -e1])  # cond -> Happens
        assert not s.solve(assumptions=[-f1, e1])  # Happens -> cond (completion)


def test_enumerate_models_limit():
    enc = encode(domain_of(EVENTS + "Delta: Happens(E1,0).\n"))
    res = enumerate_models(enc, 1)
    assert len(res.models) == 1 and res.exhausted is False
    res = enumerate_models(enc, 0)
    assert len(res.models) == 2 and res.exhausted is True


def test_load_domain_from_file(tmp_path):
    path = tmp_path / "w.e"
    path.write_text(
        "load foundations/Root.e\nload foundations/EC.e\nsort agent\nfluent Awake(agent)\n"
        "event WakeUp(agent)\n[agent,time] Initiates(WakeUp(agent),Awake(agent),time).\n"
        "agent James\n!HoldsAt(Awake(James),0).\nDelta: Happens(WakeUp(James),0).\n"
        "completion Delta Happens\nrange time 0 1\nrange offset 1 1\n"
    )
    r = run(load_domain(str(path)), 0)
    assert r.count == 1
    assert listing_lines(r.models[0]) == [
        "0",
        "Happens(WakeUp(James), 0).",
        "1",
        "+Awake(James).",
        "P",
        "!Happens(WakeUp(James), 1).",
        "!ReleasedAt(Awake(James), 0).",
        "!ReleasedAt(Awake(James), 1).",
    ]


# ---------------------------------------------------------------- CNF: simplification


def test_mk_and_constants():
    assert mk_and([]) is True
    assert mk_and([True, True]) is True
    assert mk_and([1, False, 2]) is False
    assert mk_and([True, 3]) == 3
    assert mk_or([]) is False
    assert mk_or([False]) is False
    assert mk_or([1, True]) is True
    assert mk_or([False, -4]) == -4


def test_duplicates_and_complements():
    assert mk_and([1, 1]) == 1
    assert mk_or([2, 2, 2]) == 2
    assert mk_and([1, 2, -1]) is False
    assert mk_or([1, 2, -1]) is True
    n = mk_and([1, 2])
    assert mk_or([n, n]) is n
    assert mk_and([n, 1, 2]) is n


def test_flattening_and_interning():
    a = mk_and([mk_and([1, 2]), 3])
    b = mk_and([3, 2, 1])
    assert a is b
    assert a.op == "and" and set(a.kids) == {1, 2, 3} and len(a.kids) == 3
    o = mk_or([mk_or([4, 5]), mk_or([5, 6])])
    assert o is mk_or([6, 5, 4])
    assert set(o.kids) == {4, 5, 6}
    # An "or" inside an "and" is not flattened.
    mixed = mk_and([mk_or([1, 2]), 3])
    assert set(mixed.kids) == {mk_or([1, 2]), 3}
    assert mk_and([1, 2]) is not mk_or([1, 2])


def test_neg_de_morgan():
    assert neg(True) is False and neg(False) is True and neg(5) == -5
    g = mk_and([1, mk_or([2, -3])])
    assert neg(g) is mk_or([-1, mk_and([-2, 3])])
    assert neg(neg(g)) is g
    assert neg(g) is neg(g)


# ---------------------------------------------------------------- CNF: equisatisfiability

NVARS = 4


def evaluate(g, assignment: dict[int, bool]) -> bool:
    if g is True or g is False:
        return g
    if isinstance(g, int):
        return assignment[abs(g)] == (g > 0)
    values = (evaluate(k, assignment) for k in g.kids)
    return all(values) if g.op == "and" else any(values)


def formulas():
    literals = hs.sampled_from([v for i in range(1, NVARS + 1) for v in (i, -i)])
    leaves = hs.one_of(literals, hs.booleans())
    return hs.recursive(
        leaves,
        lambda kids: hs.one_of(
            hs.lists(kids, max_size=4).map(mk_and),
            hs.lists(kids, max_size=4).map(mk_or),
            kids.map(neg),
        ),
        max_leaves=14,
    )


def assignments():
    for bits in itertools.product((False, True), repeat=NVARS):
        yield dict(zip(range(1, NVARS + 1), bits, strict=True))


def projected_models(clauses: list[list[int]], extra: list[int] = ()) -> set[tuple[bool, ...]]:
    """Assignments of variables 1..NVARS that extend to a model of the clauses."""
    if any(len(c) == 0 for c in clauses):
        return set()
    out = set()
    with Solver(name="minisat22") as s:
        for v in range(1, NVARS + 1):
            s.add_clause([v, -v])
        for c in clauses:
            s.add_clause(c)
        for a in assignments():
            assumptions = [v if b else -v for v, b in a.items()] + list(extra)
            if s.solve(assumptions=assumptions):
                out.add(tuple(a.values()))
    return out


def truth_table(g) -> set[tuple[bool, ...]]:
    return {tuple(a.values()) for a in assignments() if evaluate(g, a)}


def builder() -> CnfBuilder:
    counter = itertools.count(NVARS + 1)
    return CnfBuilder(lambda: next(counter))


@settings(max_examples=300, deadline=None)
@given(formulas())
def test_cnf_is_equisatisfiable(g):
    cnf = builder()
    cnf.add(g)
    assert projected_models(cnf.clauses) == truth_table(g)


@settings(max_examples=200, deadline=None)
@given(formulas())
def test_lit_equiv_is_equivalent(g):
    if isinstance(g, bool):
        return
    cnf = builder()
    x = cnf.lit_equiv(g)
    assert projected_models(cnf.clauses, [x]) == truth_table(g)
    assert projected_models(cnf.clauses, [-x]) == truth_table(neg(g))


@settings(max_examples=200, deadline=None)
@given(formulas(), formulas())
def test_cnf_of_two_assertions_is_their_conjunction(g, h):
    cnf = builder()
    cnf.add(g)
    cnf.add(h)
    assert projected_models(cnf.clauses) == truth_table(mk_and([g, h]))


def test_cnf_small_cases_exact():
    cnf = builder()
    cnf.add(mk_and([1, mk_or([2, 3])]))
    assert cnf.clauses == [[1], [2, 3]]
    cnf = builder()
    cnf.add(False)
    assert cnf.clauses == [[]]
    cnf = builder()
    cnf.add(True)
    assert cnf.clauses == []
    # (1 & 2) | 3: distributed into two clauses without a new variable.
    cnf = builder()
    cnf.add(mk_or([mk_and([1, 2]), 3]))
    assert sorted(sorted(c) for c in cnf.clauses) == [[1, 3], [2, 3]]


def test_origins_follow_clauses():
    cnf = builder()
    cnf.origin = 7
    cnf.add(mk_and([1, 2]))
    cnf.origin = 8
    cnf.add(3)
    assert cnf.origins == [7, 7, 8]


# ---------------------------------------------------------------- model listing


def hand_model() -> DecModel:
    awake = ("Awake", "James")
    inside = ("In", "James", "Kitchen")
    wake = ("WakeUp", "James")
    values = {
        holds(awake, 0): False,
        holds(awake, 1): True,
        holds(awake, 2): True,
        holds(inside, 0): True,
        holds(inside, 1): True,
        holds(inside, 2): False,
        ("Happens", (wake, 0)): True,
        ("Happens", (wake, 1)): False,
        ("ReleasedAt", (awake, 0)): False,
        ("Tall", ("James",)): True,
        ("Near", ("James", 7)): False,
    }
    return DecModel(values, 0, 2)


def test_listing_with_timediff():
    assert listing_lines(hand_model()) == [
        "0",
        "In(James, Kitchen).",
        "Happens(WakeUp(James), 0).",
        "1",
        "+Awake(James).",
        "2",
        "-In(James, Kitchen).",
        "P",
        "Tall(James).",
        "!Happens(WakeUp(James), 1).",
        "!Near(James, 7).",
        "!ReleasedAt(Awake(James), 0).",
    ]


def test_listing_with_timediff_without_showpred():
    assert listing_lines(hand_model(), showpred=False) == [
        "0",
        "In(James, Kitchen).",
        "Happens(WakeUp(James), 0).",
        "1",
        "+Awake(James).",
        "2",
        "-In(James, Kitchen).",
    ]


def test_listing_without_timediff():
    assert listing_lines(hand_model(), timediff=False) == [
        "0",
        "!HoldsAt(Awake(James), 0).",
        "!ReleasedAt(Awake(James), 0).",
        "HoldsAt(In(James, Kitchen), 0).",
        "Happens(WakeUp(James), 0).",
        "1",
        "!Happens(WakeUp(James), 1).",
        "HoldsAt(Awake(James), 1).",
        "HoldsAt(In(James, Kitchen), 1).",
        "2",
        "!HoldsAt(In(James, Kitchen), 2).",
        "HoldsAt(Awake(James), 2).",
        "P",
        "!Near(James, 7).",
        "Tall(James).",
    ]


def test_model_helpers():
    m = hand_model()
    assert m.true_fluents(1) == [("Awake", "James"), ("In", "James", "Kitchen")]
    assert m.happens(0) == [("WakeUp", "James")]
    assert m.happens(1) == []
    assert m.holds(("Awake", "James"), 0) is False
    assert m.holds(("Awake", "James"), 9) is None
    assert model_json(m) == {
        "fluents": {
            "0": ["In(James, Kitchen)"],
            "1": ["Awake(James)", "In(James, Kitchen)"],
            "2": ["Awake(James)"],
        },
        "happens": {"0": ["WakeUp(James)"], "1": [], "2": []},
        "atoms": ["Tall(James)"],
    }


def test_format_value():
    assert ir.format_value(("Alive",)) == "Alive()"
    assert ir.format_value(("At", ("Box", 1), "R")) == "At(Box(1), R)"
    assert ir.format_atom("HoldsAt", (("F",), 3)) == "HoldsAt(F(), 3)"


LINES = ["a", "b", "c", "d", "e", "f", "g"]


@pytest.mark.parametrize(
    ("new", "expected"),
    [
        (LINES[:6] + ["G"], ["7c7", "< g", "---", "> G"]),
        (LINES[:5] + ["x"] + LINES[5:], ["5a6", "> x"]),
        (LINES[:5] + LINES[6:], ["6d5", "< f"]),
        (["x"] + LINES, ["0a1", "> x"]),
        (LINES[1:], ["1d0", "< a"]),
        (["a", "B", "C", "d", "e", "f", "g"], ["2,3c2,3", "< b", "< c", "---", "> B", "> C"]),
        (["a", "B", "d", "e", "f", "g"], ["2,3c2", "< b", "< c", "---", "> B"]),
        (LINES + ["h", "i"], ["7a8,9", "> h", "> i"]),
        (LINES[:2] + LINES[5:], ["3,5d2", "< c", "< d", "< e"]),
        (LINES, []),
    ],
)
def test_normal_diff(new, expected):
    assert normal_diff(LINES, new) == expected


def _diff_program(old: list[str], new: list[str], tmp: Path) -> list[str]:
    a, b = tmp / "old.txt", tmp / "new.txt"
    a.write_text("".join(x + "\n" for x in old))
    b.write_text("".join(x + "\n" for x in new))
    proc = subprocess.run(["diff", str(a), str(b)], capture_output=True, text=True)
    return proc.stdout.splitlines()


@pytest.mark.skipif(shutil.which("diff") is None, reason="no diff program")
@pytest.mark.parametrize(
    "new",
    [
        LINES[:6] + ["G"],
        LINES[:5] + ["x"] + LINES[5:],
        LINES[:5] + LINES[6:],
        ["x"] + LINES,
        LINES[1:],
        ["a", "B", "C", "d", "e", "f", "g"],
        ["a", "c", "d", "X", "f", "g", "h"],
    ],
)
def test_normal_diff_matches_diff_program(new, tmp_path):
    assert normal_diff(LINES, new) == _diff_program(LINES, new, tmp_path)


def apply_normal_diff(old: list[str], diff: list[str]) -> list[str]:
    """Apply a normal-format diff (as `patch` would)."""
    import re

    out: list[str] = []
    pos = 0  # lines of old consumed
    i = 0
    while i < len(diff):
        m = re.fullmatch(r"(\d+)(?:,(\d+))?([acd])(\d+)(?:,(\d+))?", diff[i])
        assert m, diff[i]
        lo, hi = int(m[1]), int(m[2] or m[1])
        op = m[3]
        i += 1
        if op == "a":
            out.extend(old[pos:lo])
            pos = lo
        else:
            out.extend(old[pos : lo - 1])
            for k in range(lo - 1, hi):
                assert diff[i] == f"< {old[k]}"
                i += 1
            pos = hi
            if op == "c":
                assert diff[i] == "---"
                i += 1
        while i < len(diff) and diff[i].startswith("> "):
            out.append(diff[i][2:])
            i += 1
    out.extend(old[pos:])
    return out


@settings(max_examples=300, deadline=None)
@given(
    hs.lists(hs.sampled_from("abcdef"), max_size=10),
    hs.lists(hs.sampled_from("abcdef"), max_size=10),
)
def test_normal_diff_applies(old, new):
    assert apply_normal_diff(old, normal_diff(old, new)) == new


@pytest.mark.xfail(
    strict=True,
    reason="normal_diff uses difflib's SequenceMatcher, which is not a minimal (LCS) diff: "
    "its hunks differ from the diff program's (the DEC reasoner's modeldiff uses diff)",
)
def test_normal_diff_is_minimal_like_diff_program():
    old = ["b", "d", "a", "d", "c", "b", "d", "d"]
    new = ["d", "c", "a", "c", "d"]
    # Output of GNU diff on these two files.
    assert normal_diff(old, new) == [
        "1d0",
        "< b",
        "2a2",
        "> c",
        "4d3",
        "< d",
        "6,7d4",
        "< b",
        "< d",
    ]


def test_unsat_core_names_a_mutex_declaration():
    from seecer.dec.report import describe_origin

    text = "event A\nevent B\nmutex A, B\nHappens(A,0).\nHappens(B,0).\n"
    r = run(domain_of(text + "range time 0 1\nrange offset 1 1\n"), 0)
    assert r.count == 0
    described = [describe_origin(r, o) for o in r.core]
    assert any(d in ("t.e:3:1: mutex A, B", "t.e:3:1: mutex B, A") for d in described)
    assert "t.e:4:1: Happens(A,0)" in described


# ---------------------------------------------------------------- releases, mutex, xor


@pytest.mark.parametrize(
    "extra,count",
    [
        # F0 inertial or manually released: ReleasedAt(F0,0) free (released: F0 free at
        # 1 too), so 2 models unreleased + 4 released; F1 free at 0 and inertial: x2.
        ("manualrelease F0\n", 12),
        # F0 noninertial (always released, never unreleased at the start), equal to F1.
        ("noninertial F0\n[time] HoldsAt(F0,time) <-> HoldsAt(F1,time).\n", 2),
        # Both inertial and unreleased at 0, no events: each free at 0 only.
        ("", 4),
        # xor: exactly one of them at every timepoint; mutex: at most one.
        ("xor F0, F1\n", 2),
        ("mutex F0, F1\n", 3),
    ],
    ids=["manualrelease", "noninertial", "inertial", "xor", "mutex"],
)
def test_start_releases_and_mutex_xor_model_counts(extra: str, count: int) -> None:
    dom = domain_of("fluent F0\nfluent F1\n" + extra + "range time 0 1\n")
    assert run(dom, 0, explain=False).count == count
