"""The HIE trained alone (the report's "HIE alone" row) with early stopping on the ELBO (before) and on the
point prediction's error (after), on the CPU report's recording and split: epochs run, both validation
curves, and the test errors over 1 s.

    python hie_alone_convergence.py OUT [MAX_EPOCHS]     # OUT: the CPU report's work directory
"""
import json
import sys
import time
from pathlib import Path

import numpy as np
import torch

from idagc_bench.hie_alone import HIEAlone
from idagc_bench.intent_data import load_intent_set
from idagc_bench.intent_eval import evaluate

torch.set_num_threads(1)
out, epochs = Path(sys.argv[1]), int(sys.argv[2]) if len(sys.argv) > 2 else 100
split = json.loads((out / "split.json").read_text())
data = load_intent_set(out / "data")
train, test = data.of_episodes(split["train_episodes"]), data.of_episodes(split["test_episodes"])


class Traced(HIEAlone):
    """Records the ELBO and the point prediction's error on the validation rows after every epoch."""

    def __init__(self, stop_on_elbo: bool, **kwargs):
        super().__init__(**kwargs)
        self.stop_on_elbo, self.curves = stop_on_elbo, []

    def _validation_loss(self, xn, yn, w):
        elbo, recon = float(self._loss(xn, yn, w)), float(super()._validation_loss(xn, yn, w))
        self.curves.append((elbo, recon))
        return torch.tensor(elbo if self.stop_on_elbo else recon)


results = {}
for name, stop_on_elbo in (("ELBO (before)", True), ("point prediction (after)", False)):
    start = time.time()
    model = Traced(stop_on_elbo, epochs=epochs, batch_size=64)
    rows = evaluate({name: model}, train, test, split["held_out_profile"], progress=False)
    by_slice = {r["slice"]: r for r in rows}
    results[name] = {"epochs_run": model.epochs_run, "seconds": round(time.time() - start),
                     "validation": model.curves,
                     **{s: {k: by_slice[s][k] for k in ("e_avg_mm", "ade_1s_mm", "fde_1s_mm", "min_ade_1s_mm")}
                        for s in ("all", "after intent change")}}
    print(name, json.dumps({k: v for k, v in results[name].items() if k != "validation"}), flush=True)
(out / "hie_alone_convergence.json").write_text(json.dumps(results, indent=1))
