# Mutants that survive tools/mutation.py because they change no result: each with its source line, the
# mutated line (as cosmic-ray's diff prints them) and why it is equivalent. A surviving mutant that is not
# here is a blind spot of the tests: kill it with a test against an independent value, or, if it is
# equivalent, add it here with the reason.
# (Entries are keyed by the file that holds the line; the packages' files are `<package>.<file>`.)

indicators:
  - line: "pad = int(math.ceil(40.0 / (2 * math.pi * f0 * dt)))"
    mutant: "pad = int(math.ceil(40.0 / (2 / math.pi * f0 * dt)))"
    reason: >-
      pi^2 = 9.9 times more zero padding of the KB weighting's FFT: the tail left to wrap round is smaller
      still (exp(-395) instead of exp(-40)), the same numbers at more cost
  - line: "n = np.arange(int(np.floor(10 * np.log10(low / 1000.0))), int(np.ceil(10 * np.log10(high / 1000.0))) + 1)"
    mutant: "n = np.arange(int(np.floor(10 * np.log10(low / 1000.0))), int(np.ceil(10 * np.log10(high * 1000.0))) + 1)"
    reason: >-
      a longer list of candidate band numbers; the next line keeps only the centres up to high 10^0.05, so
      the bands returned are the same
  - line: "if x.shape[-1] > 1:"
    mutant: "if x.shape[-1] >= 1:"
    reason: >-
      for a one-sample record the branch filters the empty x[..., 1:] (scipy's lfilter returns an empty
      array) and leaves out = 0, as skipping it does
  - line: "if x.shape[-1] > 1:"
    mutant: "if x.shape[-1] > 0:"
    reason: the same as ">= 1" (shape is an integer)
  - line: "return np.maximum(out, 0.0)"
    mutant: "return np.maximum(out, -1.0)"
    reason: >-
      the clip never acts: the recursion's coefficients a = exp(-u), c = 1 - (1 - a)/u and
      1 - a - c = (1 - a)/u - a (u = dt/tau) are all >= 0 (the last as e^u >= 1 + u) and its input is a
      square, so the running mean square is a sum of non-negative terms; a guard kept for clarity
  - line: "x = np.rint(10 * np.log10(centre / 1000.0)).astype(int)"
    mutant: "x = np.rint(10 * np.log10(centre / 999.0)).astype(int)"
    reason: >-
      shifts 10 log10(centre / 1000), an integer for the exact base-10 centres, by 0.004 before rounding to
      the nearest integer: the same band numbers

spectra:
  - line: "def _case_table(train, track, ground, c, fe, f, *, depth=0.0, forces=True):"
    mutant: "def _case_table(train, track, ground, c, fe, f, /, depth=0.0, forces=True):"
    reason: >-
      the keyword-only marker turned positional-only marker: every caller of this private helper passes
      depth and forces by keyword, which both signatures accept
  - line: "direct = {0.0: None, float(depth): None}"
    mutant: "direct = { 1.0: None, float(depth): None}"
    reason: >-
      with every row at beta = 0 the method is "direct", which uses no table: the mutant only makes transfer
      work out an unused surface table's coverage first (the same rail, interface and ground values to the
      last digit, checked on a layer over a rigid base and on the seed 000 half-space)

interaction:
  - line: "def rail_receptance(train, track, ground, speed, excitation_frequency, *, table=None,"
    mutant: "def rail_receptance(train, track, ground, speed, excitation_frequency, /, table=None,"
    reason: >-
      the keyword-only marker turned positional-only marker: table and the arguments after it are still
      accepted by keyword (only more permissively by position too); every call gives the same numbers
  - line: "if ground is not None and table is None and fe.size > 2:"
    mutant: "if ground is not None and table is None and fe.size < 2:"
    reason: >-
      which evaluation of the ground the rail receptance takes, a table (for many excitation frequencies) or
      the direct kernel: the two agree to 2e-6 of the largest term (the Mk3 coach on seed 000's track and
      ground at 2, 10, 40 Hz, measured), far inside every tolerance; a speed choice
  - line: "k = suspension_stiffness(springs, mass.shape[0], omega) - omega[:, None, None] ** 2 * mass[None]"
    mutant: "k = suspension_stiffness(springs, mass.shape[ -1], omega) - omega[:, None, None] ** 2 * mass[None]"
    reason: the train's mass matrix is square, so its first and last dimensions are the same

track.free_waves:
  - line: "c_cr = float(np.nanmin(2 * np.pi * f[:, None] / np.where(beta > 0, beta, np.nan)))"
    mutant: "c_cr = float(np.nanmin(2 * np.pi * f[:, None] / np.where(beta >= 0, beta, np.nan)))"
    reason: >-
      a free wavenumber of exactly 0 at a frequency f > 0 gives the speed +inf, which never is the minimum
      (the frequency grid starts at 0.05 Hz, so 0/0 cannot occur); the warning's speed is the same
  - line: "q = -0.5 * (b + np.copysign(np.sqrt(np.where(disc >= 0, disc, np.nan)), b))"
    mutant: "q = -0.5 * (b + np.copysign(np.sqrt(np.where(disc != 0, disc, np.nan)), b))"
    reason: >-
      a negative discriminant still gives NaN (the square root of a negative float, under errstate), and
      only a discriminant of exactly 0 (a double root of a fitted quadratic in floating point) is treated
      differently

freefield.response:
  - line: "keep = tr.frequency <= f_max * (1 + 1e-9) + 1.0 / tr.duration  # a longer Transfer: its band to f_max"
    mutant: "keep = tr.frequency <= f_max * (1 + 1e-9) + 1.0 ** tr.duration  # a longer Transfer: its band to f_max"
    reason: >-
      keeps a given Transfer's bins up to f_max + 1 Hz instead of f_max + 1/duration: the raised-cosine taper
      two lines below is 0 from f_max on, so the extra bins add nothing
  - line: "moving = spread > _STILL * spread.max() if spread.max() > 0 else np.zeros(spread.shape, dtype=bool)"
    mutant: "moving = spread >= _STILL * spread.max() if spread.max() > 0 else np.zeros(spread.shape, dtype=bool)"
    reason: >-
      differs only for a source whose force range equals the threshold exactly (a tie of floats); with
      spread.max() > 0 the threshold is > 0, so still sources stay still

freefield.transfer_functions:
  - line: "_BLOCK_BYTES = 64 * 2**20"
    mutant: "_BLOCK_BYTES = 65 * 2**20"
    reason: the size of the blocks the frequencies are computed in (memory, not numbers)
  - line: "block = min(n_f, max(chunk, (_BLOCK_BYTES // (16 * k.size)) // chunk * chunk))"
    mutant: "block = min(n_f, max(chunk, (_BLOCK_BYTES // (16 + k.size)) // chunk * chunk))"
    reason: >-
      more frequencies per block of the transfer's computation (memory); each frequency is computed alone,
      so the numbers are the same

timedomain.system:
  - line: "elif suspension.damping > 0:"
    mutant: "elif suspension.damping != 0:"
    reason: tg.Suspension refuses a negative damping (ValueError), so != 0 and > 0 select the same suspensions

kernels.timedomain:
  - line: "q_new[i] = q[i] + dt * qd[i] + 0.5 * dt * dt * qdd[i]"
    mutant: "q_new[i] = q[i] + dt * qd[i] + 0.5 ** dt * dt * qdd[i]"
    reason: >-
      the first guess of the Newton iteration on the vehicle and the contact forces (the Taylor step of the
      last state): a guess off by dt^2 qdd / 2 converges to the same state, to the iteration's tolerance
      (the tram's contact force over 0.3 s on seed 003's track: 1.3e-12 of its largest value, measured)
  - line: "slope[1] = 1.0 - 4.0 * xi + 3.0 * x2"
    mutant: "slope[1] = 1.0 - 4.0 * xi + 3.0 + x2"
    reason: >-
      hermite's slopes are computed for its callers but no caller reads them (the contact and the record
      points use the shape functions only): dead output, to be removed with the slopes' array

kernels.linalg:
  - line: "if big == 0.0:"
    mutant: "if big <= 0.0:"
    reason: big is an absolute value (>= 0), so <= 0 and == 0 are the same test

kernels.coupling:
  - line: "_vertical(b, g, k2, grz, gzz, strip_transform(g, half_width, 0), subtract, a_top[i], b_top[i], c_top[i], d_top[i],"
    mutant: "_vertical(b, g, k2, grz, gzz, strip_transform(g, half_width, -1), subtract, a_top[i], b_top[i], c_top[i], d_top[i],"
    reason: strip_transform treats every mode but 2 (rocking) as the uniform strip, so -1 is mode 0
  - line: "elif fast and k >= kmin and k <= kmax and abs(w) <= vmax * k:"
    mutant: "elif fast and k >= kmin and k <= kmax and abs(w) < vmax * k:"
    reason: >-
      a point exactly on the table's phase-velocity edge is evaluated directly instead of from the table: the
      same value to the table's accuracy, and only for a tie of floats
  - line: "if jj == 0:"
    mutant: "if jj <= 0:"
    reason: jj is a loop index from 0 (range), so <= 0 and == 0 are the same test

kernels.dispersion:
  - line: "elif f2 * prev_f > 0.0 and prev_f * fj > 0.0 and abs(prev_f) < abs(f2) and abs(prev_f) < abs(fj):"
    mutant: "elif f2 / prev_f > 0.0 and prev_f * fj > 0.0 and abs(prev_f) < abs(f2) and abs(prev_f) < abs(fj):"
    reason: >-
      a quotient has the sign of the product; at prev_f = 0 the next test (prev_f * fj > 0) is false either
      way, so the condition is the same
  - line: "e = b - a"
    mutant: "e = b + a"
    reason: >-
      Brent's first previous-step size: it decides only whether the first iteration may interpolate; the
      iteration converges to the same root within its tolerance either way (measured: the phase velocities of
      6 modes at 40 frequencies on the grounds of [TGV], [Kouroussis2012] and [Kouroussis2010] identical to
      the bit)
  - line: "q = q_hi * (j + 1.0) / (n + 1.0)"
    mutant: "q = q_hi * (j + 1.0) / (n ** 1.0)"
    reason: >-
      the scan's extra samples in a slow layer shifted by one spacing (the last at q_hi, clipped to c_hi): the
      scan still brackets every root and Brent refines each to the tolerance (measured as above: largest
      relative change 4.4e-13, below the 1e-12 root tolerance)
