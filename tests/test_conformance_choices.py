"""Where seecer departs from the DEC reasoner on purpose: each choice stated in the
README's Conformance section is pinned here (the DEC reasoner's own result is
given in the comment)."""

from __future__ import annotations

from pathlib import Path

import pytest

from seecer.dec.completion import MAX_CLAUSES
from seecer.dec.errors import DecSemanticError
from seecer.dec.reasoner import load_domain, run
from seecer.report.json import model as model_json

EC = "load foundations/Root.e\nload foundations/EC.e\n"
T1 = "range time 0 1\nrange offset 1 1\n"


def solve(tmp_path: Path, text: str):
    path = tmp_path / "d.e"
    path.write_text(text, encoding="utf-8")
    return run(load_domain(str(path), []), 0, explain=False)


def fluents(result, t: int) -> list[list[str]]:
    return [model_json(m)["fluents"][str(t)] for m in result.models]


def test_no_variables_is_one_model(tmp_path):
    # The DEC reasoner prints "no models found"; the empty interpretation is a model.
    r = solve(
        tmp_path, EC + "sort obj\nobj O1\npredicate P(obj)\nrange time 0 0\nrange offset 1 1\n"
    )
    assert r.count == 1


def test_tautology_mentions_no_atom(tmp_path):
    # The DEC reasoner counts Big(0), Big(1) as free variables: 4 models.
    r = solve(tmp_path, EC + "predicate Big(time)\n[time] Big(time) <-> Big(time).\n" + T1)
    assert r.count == 1


def test_atom_only_in_a_satisfied_clause_is_not_counted(tmp_path):
    # Red(D1) is known true (unit clause), so [Red(D1), Blue(D1)] is satisfied and
    # Blue(D1) occurs in no clause. The DEC reasoner counts it free: 2 models.
    text = EC + "sort door\ndoor D1, D2\npredicate Red(door)\npredicate Blue(door)\n"
    text += "Theta: Red(D1).\n[door] Red(door) | Blue(door).\ncompletion Theta Red\n" + T1
    r = solve(tmp_path, text)
    assert r.count == 1
    assert set(model_json(r.models[0])["atoms"]) >= {"Red(D1)", "Blue(D2)"}


EFFECT = (
    EC
    + "sort obj\nobj O1\nfluent F(obj)\nevent E(obj)\n{prefix} Initiates(E(obj),F(obj),time).\n"
    + "Happens(E(O1),0).\n!HoldsAt(F(O1),0).\ncompletion Happens\n"
    + T1
)


@pytest.mark.parametrize("prefix", ["[obj,time]", "[obj] [time]"])
def test_split_quantifier_prefix_is_one_effect_axiom(tmp_path, prefix):
    # The DEC reasoner's frame axioms miss an effect axiom with a split prefix.
    r = solve(tmp_path, EFFECT.format(prefix=prefix))
    assert r.count == 1
    assert fluents(r, 1) == [["F(O1)"]]


def test_effect_axiom_without_quantifier(tmp_path):
    text = EC + "fluent F()\nevent E()\nInitiates(E(),F(),0).\nHappens(E(),0).\n"
    text += "!HoldsAt(F(),0).\ncompletion Happens\n" + T1
    r = solve(tmp_path, text)
    assert r.count == 1 and fluents(r, 1) == [["F()"]]


def test_out_of_range_effect_condition_keeps_inertia(tmp_path):
    # At time 0 the condition HoldsAt(A(),-1) is out of range: that effect instance
    # is dropped, the frame axioms stay, and F stays false. The DEC reasoner drops
    # the frame-axiom instance too, so F(1) is free there (4 models).
    text = EC + "fluent A()\nfluent F()\nevent E()\n"
    text += "[time] HoldsAt(A(),time-1) -> Initiates(E(),F(),time).\n"
    text += "Happens(E(),0).\n!HoldsAt(F(),0).\ncompletion Happens\n" + T1
    r = solve(tmp_path, text)
    assert r.count == 2
    assert all("F()" not in state for state in fluents(r, 1))


@pytest.mark.parametrize("option", ["option encoding 3\n", ""])
def test_effects_on_noninertial_fluents_apply_in_both_encodings(tmp_path, option):
    # DEC9 needs !ReleasedAt(N,1), but a noninertial fluent is always released:
    # the event cannot happen. The DEC reasoner's encoding 3 skips the effect.
    text = option + EC + "fluent N()\nnoninertial N\nevent E()\n"
    text += "[time] Initiates(E(),N(),time).\nHappens(E(),0).\ncompletion Happens\n" + T1
    assert solve(tmp_path, text).count == 0


def test_encoding3_time_condition_causes_no_change(tmp_path):
    # The DEC reasoner's encoding 3 gives a model where F becomes true uncaused.
    text = "option encoding 3\n" + EC + "fluent F()\nevent E()\n"
    text += "[time] time = 0 -> Initiates(E(),F(),time).\n!HoldsAt(F(),0).\n"
    text += "completion Happens\n" + T1
    r = solve(tmp_path, text)
    assert r.count == 1 and fluents(r, 1) == [[]]


def test_completion_of_a_huge_sentence_is_refused_with_its_position(tmp_path):
    # Reading completion clauses off a sentence needs its CNF; an iff chain doubles it.
    n = MAX_CLAUSES.bit_length() + 1
    parts = " <-> ".join(f"Q{i}()" for i in range(n))
    decls = "".join(f"predicate Q{i}()\n" for i in range(n))
    text = EC + decls + "predicate P()\n" + f"P() | ({parts}).\ncompletion P\n" + T1
    with pytest.raises(DecSemanticError) as info:
        solve(tmp_path, text)
    assert "clauses in CNF" in str(info.value)
    assert info.value.span.line == 3 + n + 1


def test_effect_predicate_in_a_constraint_is_the_circumscribed_one(tmp_path):
    # No effect axiom initiates F, so !Initiates(E(),F(),t) is true while grounding and
    # the clause is satisfied; Happens(D(),0) is in no clause and false. The DEC
    # reasoner rewrites such a sentence as it rewrites effect axioms.
    text = EC + "fluent F()\nevent E()\nevent D()\n"
    text += "[time] !Initiates(E(),F(),time) | Happens(D(),time).\ncompletion Happens\n" + T1
    r = solve(tmp_path, text)
    assert r.count == 2
    assert all(model_json(m)["happens"]["0"] == [] for m in r.models)
