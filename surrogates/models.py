"""Regression models with the scikit-learn API: a torch deep ensemble and a Gaussian
process baseline.

Both take encoded inputs ``X`` (n, d) (see :class:`surrogates.surrogate.Surrogate`) and
targets ``y`` (n,) or (n, k), and predict a mean and a standard deviation that covers
both what the model does not know and the scatter of the data itself (for a campaign:
between irregularity seeds).

- :class:`DeepEnsemble` (Lakshminarayanan, Pritzel & Blundell 2017, "Simple and scalable
  predictive uncertainty estimation using deep ensembles"): ``n_members`` MLPs, each
  giving a mean and a variance per output, trained on the Gaussian negative
  log-likelihood (optionally beta-NLL) from its own initialisation, with its own
  early-stopping split. The
  prediction is the mixture: mean of the member means; variance = mean of the member
  variances (aleatoric: the data's scatter) + variance of the member means (epistemic:
  disagreement, large away from the data). :meth:`DeepEnsemble.predict_components`
  returns both parts.
- :class:`GaussianProcess`: scikit-learn's ``GaussianProcessRegressor`` per output with
  a constant x anisotropic Matern-5/2 kernel plus a white-noise term (the scatter),
  ``normalize_y``; the predicted std includes the noise.

Fitted state ends in an underscore; :meth:`state` / :meth:`from_state` give plain
arrays and JSON for saving without pickle.
"""
from __future__ import annotations

import warnings

import numpy as np
from sklearn.base import BaseEstimator, RegressorMixin
from sklearn.exceptions import ConvergenceWarning


def _as_2d(y) -> np.ndarray:
    y = np.asarray(y, float)
    return y[:, None] if y.ndim == 1 else y


def _check_fitted(est, attr: str) -> None:
    if not hasattr(est, attr):
        raise RuntimeError(f"{type(est).__name__} is not fitted: call fit(X, y) first")


# ---------------------------------------------------------------------- deep ensemble
class DeepEnsemble(RegressorMixin, BaseEstimator):
    """Deep ensemble of Gaussian MLPs (torch), trained on the negative log-likelihood.

    Parameters
    ----------
    n_members : int
        Networks in the ensemble.
    hidden : tuple of int
        Widths of the hidden layers (SiLU activations).
    max_epochs : int
        Full-batch Adam epochs at most, per member.
    lr : float
        Adam learning rate.
    weight_decay : float
        Decoupled weight decay (AdamW).
    validation_fraction : float
        Share of the data each member holds out (its own random split) to stop early.
    patience : int
        Epochs without a better validation loss before a member stops (its best
        weights are kept).
    min_std : float
        Floor of a member's predicted std, in standardised target units.
    beta : float
        beta-NLL weight (Seitzer et al. 2022, "On the pitfalls of heteroscedastic
        uncertainty estimation with probabilistic neural networks"): each point's
        negative log-likelihood is weighted by its predicted variance to the power beta
        (not differentiated). 0 is the plain Gaussian NLL, which learns the mean poorly
        where the scatter is large (residuals there count 1/variance); 0.5 restores
        part of their weight; 1 weights the mean as least squares does.
    random_state : int
        Seed of the initialisations and splits.
    """

    def __init__(self, n_members: int = 5, hidden: tuple = (64, 64), max_epochs: int = 3000,
                 lr: float = 3e-3, weight_decay: float = 1e-4, validation_fraction: float = 0.15,
                 patience: int = 300, min_std: float = 1e-3, beta: float = 0.0,
                 random_state: int = 0):
        self.n_members = n_members
        self.hidden = hidden
        self.max_epochs = max_epochs
        self.lr = lr
        self.weight_decay = weight_decay
        self.validation_fraction = validation_fraction
        self.patience = patience
        self.min_std = min_std
        self.beta = beta
        self.random_state = random_state

    # the network of one member: X -> (mean, raw variance) per output
    def _network(self, d: int, k: int):
        import torch.nn as nn

        layers, w = [], d
        for h in self.hidden:
            layers += [nn.Linear(w, int(h)), nn.SiLU()]
            w = int(h)
        layers.append(nn.Linear(w, 2 * k))
        return nn.Sequential(*layers).double()

    def _heads(self, net, X):
        import torch.nn.functional as F

        out = net(X)
        k = out.shape[1] // 2
        std = F.softplus(out[:, k:]) + self.min_std
        return out[:, :k], std * std

    def fit(self, X, y) -> "DeepEnsemble":
        import torch

        X = np.asarray(X, float)
        Y = _as_2d(y)
        if X.ndim != 2 or X.shape[0] != Y.shape[0]:
            raise ValueError(f"X {X.shape} and y {Y.shape}: need X (n, d) and y (n,) or (n, k)")
        if X.shape[0] < 4:
            raise ValueError(f"DeepEnsemble.fit: {X.shape[0]} samples; need at least 4")
        if not (np.isfinite(X).all() and np.isfinite(Y).all()):
            raise ValueError("DeepEnsemble.fit: X and y must be finite")
        n, d = X.shape
        k = Y.shape[1]
        self.n_features_in_, self.n_outputs_ = d, k
        self.y_mean_ = Y.mean(0)
        self.y_scale_ = np.where(Y.std(0) > 0, Y.std(0), 1.0)
        Ys = (Y - self.y_mean_) / self.y_scale_
        rng = np.random.default_rng(self.random_state)
        Xt, Yt = torch.from_numpy(X), torch.from_numpy(Ys)
        beta = float(self.beta)

        def nll(mu, y, var, b=beta):
            point = 0.5 * (torch.log(var) + (y - mu) ** 2 / var)
            return (point * var.detach() ** b).mean() if b else point.mean()

        self.members_, self.epochs_ = [], []
        for m in range(self.n_members):
            torch.manual_seed(int(rng.integers(2**31)))
            net = self._network(d, k)
            perm = rng.permutation(n)
            n_val = int(round(self.validation_fraction * n)) if n >= 10 else 0
            val, tr = perm[:n_val], perm[n_val:]
            opt = torch.optim.AdamW(net.parameters(), lr=self.lr, weight_decay=self.weight_decay)
            best, best_state, since, ep = np.inf, None, 0, 0
            for ep in range(self.max_epochs):
                opt.zero_grad()
                mu, var = self._heads(net, Xt[tr])
                loss = nll(mu, Yt[tr], var)
                loss.backward()
                opt.step()
                if n_val:
                    with torch.no_grad():
                        mu, var = self._heads(net, Xt[val])
                        vl = float(nll(mu, Yt[val], var, 0.0))   # stop on the plain NLL
                    if vl < best - 1e-6:
                        best, since = vl, 0
                        best_state = {kk: v.clone() for kk, v in net.state_dict().items()}
                    else:
                        since += 1
                        if since >= self.patience:
                            break
            if best_state is not None:
                net.load_state_dict(best_state)
            net.eval()
            self.members_.append(net)
            self.epochs_.append(ep + 1)
        return self

    def predict_components(self, X) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Mean, aleatoric std and epistemic std, (n, k) each, in target units."""
        import torch

        _check_fitted(self, "members_")
        X = np.asarray(X, float)
        if X.ndim != 2 or X.shape[1] != self.n_features_in_:
            raise ValueError(f"X {X.shape}: expected (n, {self.n_features_in_})")
        Xt = torch.from_numpy(X)
        mus, vars_ = [], []
        with torch.no_grad():
            for net in self.members_:
                mu, var = self._heads(net, Xt)
                mus.append(mu.numpy())
                vars_.append(var.numpy())
        mus, vars_ = np.stack(mus), np.stack(vars_)
        mean = mus.mean(0)
        alea = np.sqrt(vars_.mean(0)) * self.y_scale_
        epi = mus.std(0) * self.y_scale_
        return mean * self.y_scale_ + self.y_mean_, alea, epi

    def predict(self, X, return_std: bool = False):
        mean, alea, epi = self.predict_components(X)
        std = np.sqrt(alea**2 + epi**2)
        if self.n_outputs_ == 1:
            mean, std = mean[:, 0], std[:, 0]
        return (mean, std) if return_std else mean

    # ------------------------------------------------------------------ persistence
    def state(self) -> tuple[dict, dict]:
        """(tensors, JSON metadata) of the fitted ensemble."""
        _check_fitted(self, "members_")
        tensors = {f"member{i}.{k}": v for i, net in enumerate(self.members_)
                   for k, v in net.state_dict().items()}
        meta = {"params": {**self.get_params(), "hidden": list(self.hidden)},
                "n_features_in": self.n_features_in_, "n_outputs": self.n_outputs_,
                "y_mean": self.y_mean_.tolist(), "y_scale": self.y_scale_.tolist(),
                "epochs": list(self.epochs_)}
        return tensors, meta

    @classmethod
    def from_state(cls, tensors: dict, meta: dict) -> "DeepEnsemble":
        p = dict(meta["params"])
        p["hidden"] = tuple(p["hidden"])
        est = cls(**p)
        est.n_features_in_, est.n_outputs_ = meta["n_features_in"], meta["n_outputs"]
        est.y_mean_, est.y_scale_ = np.array(meta["y_mean"]), np.array(meta["y_scale"])
        est.epochs_ = list(meta["epochs"])
        est.members_ = []
        for i in range(est.n_members):
            net = est._network(est.n_features_in_, est.n_outputs_)
            prefix = f"member{i}."
            net.load_state_dict({k[len(prefix):]: v for k, v in tensors.items()
                                 if k.startswith(prefix)})
            net.eval()
            est.members_.append(net)
        return est


# ---------------------------------------------------------------------- Gaussian process
class GaussianProcess(RegressorMixin, BaseEstimator):
    """Gaussian-process baseline: one scikit-learn GPR per output, constant x Matern-5/2
    (a length scale per input) + white noise, hyper-parameters by maximum marginal
    likelihood.

    Parameters
    ----------
    nu : float
        Matern smoothness.
    n_restarts_optimizer : int
        Restarts of the hyper-parameter optimisation.
    random_state : int
        Seed of the restarts.
    """

    def __init__(self, nu: float = 2.5, n_restarts_optimizer: int = 3, random_state: int = 0):
        self.nu = nu
        self.n_restarts_optimizer = n_restarts_optimizer
        self.random_state = random_state

    def _kernel(self, d: int):
        from sklearn.gaussian_process.kernels import ConstantKernel, Matern, WhiteKernel

        return (ConstantKernel(1.0, (1e-3, 1e3)) * Matern(np.ones(d), (1e-2, 1e2), nu=self.nu)
                + WhiteKernel(1e-2, (1e-6, 1e0)))

    def _gpr(self, kernel, optimizer="fmin_l_bfgs_b"):
        from sklearn.gaussian_process import GaussianProcessRegressor

        return GaussianProcessRegressor(kernel, normalize_y=True, optimizer=optimizer,
                                        n_restarts_optimizer=self.n_restarts_optimizer,
                                        random_state=self.random_state)

    def fit(self, X, y) -> "GaussianProcess":
        X = np.asarray(X, float)
        Y = _as_2d(y)
        if X.ndim != 2 or X.shape[0] != Y.shape[0]:
            raise ValueError(f"X {X.shape} and y {Y.shape}: need X (n, d) and y (n,) or (n, k)")
        self.n_features_in_, self.n_outputs_ = X.shape[1], Y.shape[1]
        self.X_train_, self.y_train_ = X.copy(), Y.copy()
        with warnings.catch_warnings():
            # a length scale at its upper bound is the GP's way of saying an input does
            # not matter (or a noise level at its lower bound: no scatter); not an error
            warnings.simplefilter("ignore", ConvergenceWarning)
            self.gprs_ = [self._gpr(self._kernel(X.shape[1])).fit(X, Y[:, j])
                          for j in range(Y.shape[1])]
        return self

    def predict(self, X, return_std: bool = False):
        _check_fitted(self, "gprs_")
        X = np.asarray(X, float)
        if X.ndim != 2 or X.shape[1] != self.n_features_in_:
            raise ValueError(f"X {X.shape}: expected (n, {self.n_features_in_})")
        out = [g.predict(X, return_std=True) for g in self.gprs_]
        mean = np.column_stack([m for m, _ in out])
        std = np.column_stack([s for _, s in out])
        if self.n_outputs_ == 1:
            mean, std = mean[:, 0], std[:, 0]
        return (mean, std) if return_std else mean

    def predict_components(self, X) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Mean, noise std (the fitted white-noise level) and the latent std, (n, k)."""
        mean, std = self.predict(X, return_std=True)
        mean, std = _as_2d(mean), _as_2d(std)
        noise = np.array([np.sqrt(g.kernel_.k2.noise_level) * g._y_train_std
                          for g in self.gprs_])[None, :] * np.ones_like(mean)
        latent = np.sqrt(np.clip(std**2 - noise**2, 0.0, None))
        return mean, noise, latent

    def state(self) -> tuple[dict, dict]:
        import torch

        _check_fitted(self, "gprs_")
        tensors = {"X_train": torch.from_numpy(self.X_train_),
                   "y_train": torch.from_numpy(self.y_train_)}
        meta = {"params": self.get_params(), "n_features_in": self.n_features_in_,
                "n_outputs": self.n_outputs_,
                "theta": [g.kernel_.theta.tolist() for g in self.gprs_]}
        return tensors, meta

    @classmethod
    def from_state(cls, tensors: dict, meta: dict) -> "GaussianProcess":
        est = cls(**meta["params"])
        X, Y = tensors["X_train"].numpy(), tensors["y_train"].numpy()
        est.n_features_in_, est.n_outputs_ = meta["n_features_in"], meta["n_outputs"]
        est.X_train_, est.y_train_ = X, Y
        est.gprs_ = []
        for j, theta in enumerate(meta["theta"]):
            k = est._kernel(X.shape[1]).clone_with_theta(np.array(theta))
            est.gprs_.append(est._gpr(k, optimizer=None).fit(X, Y[:, j]))
        return est


ESTIMATORS = {"ensemble": DeepEnsemble, "gp": GaussianProcess}
