"""Issue 22 item 2: the ELBO's scale, measured on the HIE trained alone (no images), same split as the report."""
import json, sys, time
import numpy as np, torch
from idagc_bench.hie_alone import HIEAlone
from idagc_bench.intent_data import load_intent_set
from idagc_bench.intent_eval import evaluate
from idagc_bench.baselines import ConstantVelocityBaseline, BayesianMLPBaseline

VALUES = 100 * 6

class Variant(HIEAlone):
    def __init__(self, kl_scale, free_bits, **kw):
        super().__init__(**kw); self.kl_scale, self.free_bits = kl_scale, free_bits
    def _loss(self, xn, yn, w):
        out = self.net(xn, yn, w)
        recon = (((out.future - yn) ** 2).mean(-1) * w).sum() / w.sum().clamp(min=1.0)
        kl = out.posterior.kl_to(out.prior)
        self.last_kl = kl.mean().item()
        return recon + self.kl_scale * kl.clamp_min(self.free_bits).mean()

root = "/tmp/ab/base/data"; split = json.load(open("/tmp/ab/base/split.json"))
data = load_intent_set(root)
train = data.of_episodes(split["train_episodes"]); test = data.of_episodes(split["test_episodes"])
epochs = int(sys.argv[1]) if len(sys.argv) > 1 else 30
variants = {
    "sum-KL, free bits 2 (before)": Variant(1.0, 2.0, epochs=epochs, batch_size=64),
    "per-value KL (KL/600), no free bits": Variant(1 / VALUES, 0.0, epochs=epochs, batch_size=64),
    "sum-KL, no free bits": Variant(1.0, 0.0, epochs=epochs, batch_size=64),
    "constant_velocity": ConstantVelocityBaseline(),
}
for name, v in variants.items():
    t = time.time()
    rows = evaluate({name: v}, train, test, None)
    for r in rows:
        if r["slice"] in ("all", "after intent change"):
            print(json.dumps({"variant": name, "slice": r["slice"], "e_avg_mm": r["e_avg_mm"], "ade_1s_mm": r.get("ade_1s_mm"),
                              "fde_1s_mm": r.get("fde_1s_mm"), "min_ade_1s_mm": r.get("min_ade_1s_mm"),
                              "kl_last": getattr(v, "last_kl", None), "seconds": round(time.time() - t)}), flush=True)
