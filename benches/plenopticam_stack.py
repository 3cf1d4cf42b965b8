# PlenoptiCam 0.9.3's refocusing (LfpShiftAndSum) timed on the paper frame, for the
# README's focal-stack speed table: a 1140 x 720 RGB aligned frame, m = 6, one thread.
#   REFI=1 RANGE=-6,7 python3 benches/plenopticam_stack.py   # the same 13 sub-pixel
#                     slices as `cargo bench --bench stack` (a' = -6..=6, upsampled path)
#   RANGE=1,3 python3 benches/plenopticam_stack.py           # plain path, integer shifts
# Install: pip install --no-deps plenopticam==0.9.3 (its pins do not resolve on current
# Python), then numpy scipy imageio colour-demosaicing color-space-converter depthy
# scikit-image color-matcher. Prints CPU seconds per slice. Two upstream defects are
# worked around below (and do not change the work done): a tuple-precedence bug that
# breaks the upsampled path for RGB, and scipy's removed interp2d in the final resize.
import os
import time
os.environ.setdefault("OMP_NUM_THREADS", "1"); os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import scipy.misc
if not hasattr(scipy.misc, "face"):
    scipy.misc.face = lambda *a, **k: None  # depthy imports it at module level only
import numpy as np
from plenopticam.lfp_refocuser.lfp_shiftandsum import LfpShiftAndSum
from plenopticam.cfg import PlenopticamConfig
from plenopticam.misc import PlenopticamStatus
cfg = PlenopticamConfig(); cfg.default_values()
cfg.params[cfg.ptc_leng] = 6
cfg.params[cfg.opt_refi] = bool(int(os.environ.get("REFI", "0")))
cfg.params[cfg.opt_prnt] = False
cfg.params[cfg.ran_refo] = [int(x) for x in os.environ.get("RANGE", "-6,7").split(",")]
rng = np.random.default_rng(1)  # content does not change the work
img = rng.integers(0, 256, (720, 1140, 3)).astype("float64")
sta = PlenopticamStatus()
import inspect
import textwrap
import plenopticam.lfp_refocuser.lfp_shiftandsum as mod
src = textwrap.dedent(inspect.getsource(LfpShiftAndSum.refo_from_scratch_upsample))
# upstream precedence bug for 3-channel images: (shape) if ... else (a, b, 1)
src = src.replace("m, n, P = self.lfp_img.shape if len(self.lfp_img.shape) == 3 else self.lfp_img.shape[0], self.lfp_img.shape[1], 1",
                  "m, n, P = self.lfp_img.shape if len(self.lfp_img.shape) == 3 else (self.lfp_img.shape[0], self.lfp_img.shape[1], 1)")
# the slice export to disk stubbed (not refocusing work)
src = src.replace("LfpExporter(cfg=self.cfg, sta=self.sta).save_refo_slice(a=a, refo_img=final_img)", "pass")
# misc.img_resize needs scipy's removed interp2d: a block mean of the same size instead
class _Misc:
    def __getattr__(self, k): return getattr(mod.misc, k)
    @staticmethod
    def img_resize(im, f):
        k = int(round(1 / f)); h, w = im.shape[0] // k * k, im.shape[1] // k * k
        return im[:h, :w].reshape(h // k, k, w // k, k, -1).mean(axis=(1, 3))
ns = dict(mod.__dict__); ns["misc"] = _Misc(); exec(src, ns)
LfpShiftAndSum.refo_from_scratch_upsample = ns["refo_from_scratch_upsample"]
obj = LfpShiftAndSum(lfp_img=img, cfg=cfg, sta=sta)
# the slices only (the all-in-focus step is not timed; slice export stubbed above)
t0 = time.process_time(); w0 = time.time()
obj.refo_from_scratch() if not cfg.params[cfg.opt_refi] else obj.refo_from_scratch_upsample()
t1 = time.process_time(); w1 = time.time()
n = len(obj._refo_stack)
print(f"slices {n}, CPU {t1-t0:.2f} s ({(t1-t0)/max(n,1):.2f} s a slice), wall {w1-w0:.2f} s")
