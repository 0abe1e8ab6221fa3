"""Run sizes: what `idagc-report --ablations` adds and which flags each method trains with."""

from idagc_bench.cli import build_parser
from idagc_bench.sizes import CPU, FULL


def test_ablations_add_each_table_i_row_with_its_switch_and_the_sizes_model():
    size = CPU.with_ablations()
    assert size.methods[:3] == CPU.methods and len(size.methods) == 6  # IDAGC, ACT, BAKU, then three ablations
    switches = {"IDAGC no HIE": "--policy.use_intent=false", "IDAGC no force": "--policy.use_force=false",
                "IDAGC without FiLM": "--policy.use_film=false"}
    for method, switch in switches.items():
        flags = size.train_flags(method)
        assert flags[0] == "--policy.type=idagc" and switch in flags
        assert "--policy.dim_model=128" in flags  # same model size as the IDAGC row it is compared with
        assert not any(other in flags for other in switches.values() if other != switch)
    baku = size.train_flags("BAKU")  # IDAGC less the HIE, the track token, force and the mode head; FiLM stays
    assert {"--policy.use_intent=false", "--policy.use_force=false", "--policy.use_mode_head=false",
            "--policy.extras.use_track_token=false"} <= set(baku) and "--policy.use_film=false" not in baku
    assert FULL.with_ablations() == FULL  # the full size already has them
    assert build_parser().parse_args(["--size", "cpu", "--ablations"]).ablations
