"""No kernel correction: every force term uses the kernel gradient grad_i W_ij as it is."""
from __future__ import annotations

from sphfw.sdk import KernelCorrectionPlugin


class NoKernelCorrection(KernelCorrectionPlugin):
    __doc__ = __doc__
