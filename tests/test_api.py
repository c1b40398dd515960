"""The documented public API (README) stays importable under its documented names."""
import aeroservo


def test_public_namespace_matches_the_readme():
    for name in ("Airfoil", "Aircraft", "stability_boundaries", "lqr_design", "cost_grid", "channel_zeros",
                 "stability_index", "theodorsen_function", "t_functions"):
        assert name in aeroservo.__all__ and hasattr(aeroservo, name)


def test_readme_example_runs():
    import re
    from pathlib import Path
    text = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    namespace = {}
    exec("\n".join(blocks), namespace)  # noqa: S102 - our own README, run as written
    assert namespace["law"].status == "ok"
