"""What the CLI says: the platform first, the step a resume starts from, each leg."""

import pytest
import yaml

from openmm_rings.cli import main


def test_run_names_its_platform_on_the_first_line(tiny_protocol, tmp_path, capsys):
    assert main(["run", str(tiny_protocol), "--out", str(tmp_path / "a")]) == 0
    first = capsys.readouterr().out.splitlines()[0]
    assert first.startswith("platform: Reference (as asked; double precision")
    auto = tmp_path / "auto.yaml"
    auto.write_text(tiny_protocol.read_text().replace(", platform: Reference", ""))
    assert "platform" not in yaml.safe_load(auto.read_text())["step"]
    assert main(["validate", str(auto)]) == 0
    capsys.readouterr()
    assert main(["run", str(auto), "--out", str(tmp_path / "b")]) == 0
    first = capsys.readouterr().out.splitlines()[0]
    assert first.startswith("platform: Reference (chosen for 48 monomers; double precision")


def test_an_absent_platform_exits_2_naming_the_field(tiny_protocol, tmp_path, capsys):
    out = tmp_path / "never"
    assert main(["run", str(tiny_protocol), "--out", str(out), "--platform", "Nope"]) == 2
    err = capsys.readouterr().err
    assert "platform" in err and "'Nope' is not available" in err
    assert not out.exists()


def test_resume_says_the_step_it_resumes_from(tiny_protocol, tmp_path, capsys, monkeypatch):
    import openmm_rings.protocol.runner as runner

    step, calls = runner.quasistatic_step, []

    def failing(*args, **kwargs):
        calls.append(1)
        if len(calls) == 11:
            raise KeyboardInterrupt("SIGTERM")
        return step(*args, **kwargs)

    out = tmp_path / "run"
    with monkeypatch.context() as patch:
        patch.setattr(runner, "quasistatic_step", failing)
        assert main(["run", str(tiny_protocol), "--out", str(out)]) == 130
    capsys.readouterr()
    assert main(["run", str(tiny_protocol), "--out", str(out), "--resume"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("platform: Reference")
    # checkpoint_every 4: steps 1-10 were taken, the checkpoint holds step 8.
    assert lines[1] == (
        f"{out}: resuming from step 8 of 53 (the last checkpoint, redoing steps 9-10); "
        "45 steps or fewer to go"
    )


def test_validate_lists_each_leg_with_direction_and_steps(tiny_protocol, capsys):
    assert main(["validate", str(tiny_protocol)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].endswith("at most 53 steps:")
    assert lines[1] == "  schedule[0]: compress 0.46782 -> 0.6 in 13 steps"
    assert lines[2] == (
        "  schedule[1] (repeat 2): decompress 0.6 -> 0.5 in 10 steps, "
        "compress 0.5 -> 0.6 in 10 steps; 40 steps in all"
    )  # 13 + 40 = 53
    assert lines[3] == (
        "  initial: Langevin dynamics at T = 1 for 1 tau (200 steps of 0.005), then the quench"
    )
    assert len(lines) == 4


def test_validate_says_how_long_a_preparation_to_a_travel_may_take(tiny_protocol, tmp_path,
                                                                    capsys):
    travel = tmp_path / "travel.yaml"
    travel.write_text(tiny_protocol.read_text().replace(
        "initial: {equilibration_time: 1.0,",
        "initial: {equilibration_time: 1.0, center_travel: 1.0, timestep: 0.01,"))
    assert main(["validate", str(travel)]) == 0
    assert ("  initial: Langevin dynamics at T = 1, 1 tau at a time, until the ring centres "
            "have moved 1 ring diameter(s) (rms; at most 100000 tau, dt 0.01; stored every "
            "100000 steps, resumable), then the quench") in capsys.readouterr().out


def test_validate_states_the_limit_cycle_tolerance_scaled_to_the_ring_count(
    tiny_protocol, tmp_path, capsys
):
    # 2e-3 stated for 1 ring applies at the protocol's 4 rings as 2e-3 * sqrt(1 / 4)
    until = tmp_path / "until.yaml"
    until.write_text(tiny_protocol.read_text().replace(
        "  - repeat: 2\n",
        "  - until: {probes: [0.55], tolerance: 2.0e-3, reference_rings: 1, consecutive: 2,"
        " max_cycles: 5}\n"))
    assert main(["validate", str(until)]) == 0
    assert ("schedule[1] (until a limit cycle: P at the probes changes by less than 0.001 on "
            "2 consecutive cycle(s), at most 5 cycles)") in capsys.readouterr().out


def test_validate_shows_a_first_leg_that_decompresses(tiny_protocol, tmp_path, capsys):
    down = tmp_path / "down.yaml"
    down.write_text(tiny_protocol.read_text().replace("  - to: 0.60\n", "  - to: 0.30\n"))
    assert main(["validate", str(down)]) == 0
    out = capsys.readouterr().out
    assert "  schedule[0]: decompress " in out and " -> 0.3 in " in out
    assert "note: the first leg decompresses (its target 0.3 lies below rho_0 = " in out


def _sweep(tmp_path, tiny_protocol, axes):
    base = yaml.safe_load(tiny_protocol.read_text())
    path = tmp_path / "sweep.yaml"
    path.write_text(yaml.safe_dump({"name": "tiny-sweep", "base": base, "axes": axes}))
    return path


def test_validate_checks_a_sweep_as_a_sweep(tiny_protocol, tmp_path, capsys):
    assert main(["validate", str(_sweep(tmp_path, tiny_protocol, {"seed": [1, 2]}))]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert "valid sweep 'tiny-sweep'. 2 runs over seed, at most 106 steps in all:" in lines[0]
    assert [line.split(":")[0].strip() for line in lines[1:]] == ["seed-1", "seed-2"]
    assert all("the first leg compresses to 0.6" in line for line in lines[1:])


@pytest.mark.parametrize(
    ("axes", "field"),
    [({"step.alpha": [1.5]}, "step.alpha"), ({"system.n_rings": ["four"]}, "system.n_rings")],
)
def test_validate_names_the_bad_field_of_a_sweep(tiny_protocol, tmp_path, capsys, axes, field):
    assert main(["validate", str(_sweep(tmp_path, tiny_protocol, axes))]) == 2
    assert field in capsys.readouterr().err


def test_validate_says_a_long_fixed_preparation_is_stored_too(tiny_protocol, tmp_path, capsys):
    long = tmp_path / "long.yaml"
    long.write_text(tiny_protocol.read_text().replace("equilibration_time: 1.0,",
                                                      "equilibration_time: 600.0,"))
    assert main(["validate", str(long)]) == 0
    assert ("  initial: Langevin dynamics at T = 1 for 600 tau (120000 steps of 0.005; stored "
            "every 100000 steps, resumable), then the quench") in capsys.readouterr().out
