"""Shared training loop of the learned baselines.

They all work in a frame anchored at the window's last position (translation
invariance), with per-channel standardisation fitted on the training set, and
minimise a weighted MSE: by default that of the future [x - x_now, xdot],
weighted by the future mask; a subclass may train on other (input, target,
weight) rows of each window through `_training_data`.
"""

from __future__ import annotations

import numpy as np
import torch
from torch import nn
from tqdm.auto import tqdm


def to_relative(X: np.ndarray, Y: np.ndarray | None = None):
    """Subtract the window's last position from every position channel."""
    p0 = X[:, -1:, :3]
    Xr = X.copy()
    Xr[..., :3] -= p0
    if Y is None:
        return Xr, p0
    Yr = Y.copy()
    Yr[..., :3] -= p0
    return Xr, Yr, p0


VALIDATION_FRACTION = 0.1


class Standardizer:
    def __init__(self, data: np.ndarray, center: bool = True):
        flat = data.reshape(-1, data.shape[-1])
        self.mean = (flat.mean(0) if center else np.zeros(flat.shape[-1])).astype(np.float32)
        self.std = np.maximum(flat.std(0), 1e-6).astype(np.float32)

    def __call__(self, x):
        return (x - self.mean) / self.std

    def inverse(self, x):
        return x * self.std + self.mean


class TorchBaseline:
    """Subclasses build `self.net` in `_build(n_in_channels)` and map normalised X to normalised relative Y."""

    center_targets = True  # False: targets are only scaled, so a zero output means a zero target

    def __init__(self, horizon: int = 100, hidden: int = 128, lr: float = 1e-3, epochs: int = 30,
                 batch_size: int = 256, seed: int = 0, patience: int = 5):
        """`epochs` is the most it trains; it stops earlier, with its best weights, once the validation loss
        (the last VALIDATION_FRACTION of the training rows) has not improved for `patience` epochs."""
        self.horizon, self.hidden, self.lr = horizon, hidden, lr
        self.epochs, self.batch_size, self.seed, self.patience = epochs, batch_size, seed, patience
        self.net: nn.Module | None = None
        self.epochs_run, self.validation_losses = 0, []

    # -- subclass hooks -------------------------------------------------
    def _build(self, n_channels: int, t_obs: int) -> nn.Module:
        raise NotImplementedError

    def _forward(self, xn: torch.Tensor) -> torch.Tensor:
        """(B, T_obs, C) normalised -> (B, horizon, 6) normalised relative future."""
        return self.net(xn)

    def _training_data(self, X: np.ndarray, Y: np.ndarray, mask: np.ndarray):
        """(inputs, targets, weights) per window, unnormalised: the loss is the weight-averaged MSE of
        `_forward(inputs)` against targets. Default: the relative window, its relative future, the future mask."""
        Xr, Yr, _ = to_relative(X, Y)
        return Xr, Yr, mask

    # -- common ---------------------------------------------------------
    def fit(self, X, Y, mask=None, progress: bool = False):
        X, Y = np.asarray(X, np.float32), np.asarray(Y, np.float32)[:, : self.horizon]
        mask = np.ones(Y.shape[:2], np.float32) if mask is None else np.asarray(mask, np.float32)[:, : self.horizon]
        inputs, targets, weights = self._training_data(X, Y, mask)
        self.x_norm, self.y_norm = Standardizer(inputs), Standardizer(targets, self.center_targets)
        torch.manual_seed(self.seed)
        self.net = self._build(X.shape[-1], X.shape[1])
        opt = torch.optim.Adam(self.net.parameters(), lr=self.lr)
        xs = torch.from_numpy(self.x_norm(inputs))
        ys = torch.from_numpy(self.y_norm(targets))
        ws = torch.from_numpy(weights)
        gen = torch.Generator().manual_seed(self.seed)
        # The rows come episode by episode: the last ones are mostly whole episodes the fit never sees, so the
        # validation loss measures generalisation, not memory of overlapping neighbour windows.
        n_fit = len(xs) - max(1, int(len(xs) * VALIDATION_FRACTION)) if len(xs) > 1 else len(xs)
        best, best_state, stale, self.validation_losses = float("inf"), None, 0, []
        bar = tqdm(range(self.epochs), desc=type(self).__name__, disable=not progress)
        for self.epochs_run in range(1, self.epochs + 1):
            self.net.train()
            for idx in torch.randperm(n_fit, generator=gen).split(self.batch_size):
                loss = self._loss(xs[idx], ys[idx], ws[idx])
                opt.zero_grad()
                loss.backward()
                opt.step()
            bar.update()
            if n_fit == len(xs):
                continue
            self.net.eval()
            with torch.no_grad():
                chunks = torch.arange(n_fit, len(xs)).split(4096)
                validation = sum(float(self._validation_loss(xs[i], ys[i], ws[i])) * len(i)
                                 for i in chunks) / (len(xs) - n_fit)
            self.validation_losses.append(validation)
            if validation < best:
                best, stale = validation, 0
                best_state = {k: v.clone() for k, v in self.net.state_dict().items()}
            else:
                stale += 1
                if stale >= self.patience:
                    break
        bar.close()
        if best_state is not None:
            self.net.load_state_dict(best_state)
        self.net.eval()
        return self

    def _loss(self, xn, yn, w):
        err = ((self._forward(xn) - yn) ** 2).mean(-1)
        return (err * w).sum() / w.sum().clamp(min=1.0)

    def _validation_loss(self, xn, yn, w):
        """What early stopping watches: the training loss, unless that is not the point prediction's error."""
        return self._loss(xn, yn, w)

    def _to_absolute(self, yn: torch.Tensor, p0: np.ndarray) -> np.ndarray:
        y = self.y_norm.inverse(yn.detach().numpy())
        y[..., :3] += p0
        return y

    def predict(self, X) -> np.ndarray:
        if self.net is None:
            raise RuntimeError(f"{type(self).__name__}.predict called before fit")
        X = np.asarray(X, np.float32)
        Xr, p0 = to_relative(X)
        with torch.no_grad():
            return self._to_absolute(self._forward(torch.from_numpy(self.x_norm(Xr))), p0)
