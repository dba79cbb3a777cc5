# rows.awk - one result directory of softlevel as rows of docs/paper's table (make paper).
#
#   awk -v dir=RUN [-v rig=RIGID_RUN] -v set=NAME -v variant=NAME -f rows.awk RUN/deck.ini
#
# Reads RUN/deck.ini (the effective deck, SI), RUN/series.csv and RUN/profiles.csv (and, with
# rig, RIGID_RUN/profiles.csv: the rigid companion at the same output times) and prints one CSV
# row per output time t > 0 (columns: the header printed with -v header=1). What it derives:
#   T_um4     gamma h0^3 t/eta in um^4; tau = E t/eta = 3 mu t/eta (empty when rigid);
#   expo      d ln w/d ln t: series.csv's w_exponent (exact, from the state and its derivative)
#             when it has one, else the centred difference over the neighbouring output times
#             (one-sided at the ends);
#   th_dip_m, th_bump_m  the liquid thickness h - delta at its local minimum (thin side) and
#             maximum (thick side) nearest the step: series.csv's thickness_dip_m and
#             thickness_bump_m (with their x) when it has them, else found here: parabola through
#             the extreme cell and its neighbours, empty when the nearest extremum is not below h1
#             (above h1 + h2);
#   x_d_m, h_d_m  the paper's fixed dip position (Sec. IV, Fig. 4): x_d = x_min (T/T_last)^(1/6),
#             x_min = series.csv x_dip_m at the last output (the refined minimum of h on the thin side)
#             time; h_d = h there (linear interpolation); h_d_rig_m the rigid companion's h at the
#             same x and time; dx_m the cell size;
#   h_dx_m, h_dx_rig_m  the same at x_d held fixed in x (x_min itself, the paper's words "the
#             (time-independent) position"); init_w_m the tanh width of a smooth_step start
#             (0 for the sharp step).
# The step is at x = 0 in every deck of inputs/paper.

function interp(xx, pre, m,    i) {   # h of the current block of pre ("s" or "r", m cells) at xx
  for (i = 1; i < m; i++) {
    if (pre == "s" && X[i] <= xx && xx <= X[i + 1]) return H[i] + (H[i + 1] - H[i]) * (xx - X[i]) / (X[i + 1] - X[i])
    if (pre == "r" && XR[i] <= xx && xx <= XR[i + 1]) return HR[i] + (HR[i + 1] - HR[i]) * (xx - XR[i]) / (XR[i + 1] - XR[i])
  }
  return ""
}
# the next time block of file into X, H, D (pre "s") or XR, HR, DR (pre "r"), by cell index;
# returns its cell count, 0 at the end (global arrays: mawk passes none it has not seen yet)
function put(pre, m, f) {
  if (pre == "s") { X[m] = f[2] + 0; H[m] = f[3] + 0; D[m] = f[4] + 0 }
  else { XR[m] = f[2] + 0; HR[m] = f[3] + 0 }
}
function block(file, pre,    line, f, m) {
  m = 0
  if (pend[pre] != "") { split(pend[pre], f, ","); m = 1; tb[pre] = f[1]; put(pre, m, f); pend[pre] = "" }
  while ((getline line < file) > 0) {
    if (line == "" || line ~ /^t_s/) continue
    split(line, f, ",")
    if (m > 0 && f[1] != tb[pre]) { pend[pre] = line; return m }
    tb[pre] = f[1]; m++; put(pre, m, f)
  }
  close(file)
  return m
}
# parabolic vertex through the thickness at cells i-1, i, i+1: sets VX, VF
function vertex(i,    fm, f0, fp, den, dx) {
  fm = th(i - 1); f0 = th(i); fp = th(i + 1)
  den = fm - 2 * f0 + fp; dx = X[i + 1] - X[i]
  if (den == 0) { VX = X[i]; VF = f0; return }
  VX = X[i] + dx * (fm - fp) / (2 * den); VF = f0 - (fm - fp) * (fm - fp) / (8 * den)
}
function th(i) { return H[i] - D[i] }
BEGIN {
  FS = "="
  if (header) {
    print "set,variant,run,h1_m,h2_m,h0_m,mu_Pa,eta_Pa_s,s0_m,type,mobility,drag,liquid,wall_shear,k,t_s,T_um4,tau,w_m,expo,x_dip_m,h_dip_m,x_bump_m,h_bump_m,x_thd_m,th_dip_m,x_thb_m,th_bump_m,delta_max_m,x_d_m,h_d_m,h_d_rig_m,dx_m,h_dx_m,h_dx_rig_m,init_w_m"
    exit
  }
}
/^\[/ { sec = $0; gsub(/[][ ]/, "", sec); next }
/=/ { k = $1; gsub(/ /, "", k); v = $2; sub(/^ +/, "", v); split(v, vv, " "); P[sec "." k] = vv[1] }
END {
  if (header) exit
  h1 = P["film.h1"]; h2 = P["film.h2"]; h0 = h1 + h2 / 2; gam = P["film.gamma"]; eta = P["film.eta"]
  type = P["substrate.type"]; mu = P["substrate.mu"]; if (mu == "" && P["substrate.E"] != "") mu = P["substrate.E"] / 3
  s0 = P["substrate.s0"]
  # series.csv by column name
  n = 0
  while ((getline line < (dir "/series.csv")) > 0) {
    m = split(line, f, ",")
    if (n == 0) { for (j = 1; j <= m; j++) C[f[j]] = j; n = 1; continue }
    if (f[C["t_s"]] + 0 == 0) continue
    t[n] = f[C["t_s"]] + 0; w[n] = f[C["w_m"]]; xd[n] = f[C["x_dip_m"]]; hd[n] = f[C["h_dip_m"]]
    xb[n] = f[C["x_bump_m"]]; hb[n] = f[C["h_bump_m"]]; dm[n] = f[C["delta_max_m"]]
    we[n] = ("w_exponent" in C) ? f[C["w_exponent"]] : ""
    if ("thickness_dip_m" in C) {
      qxd[n] = f[C["x_thin_dip_m"]]; qd[n] = f[C["thickness_dip_m"]]; qxb[n] = f[C["x_thick_bump_m"]]; qb[n] = f[C["thickness_bump_m"]] }
    n++
  }
  close(dir "/series.csv"); n--
  if (rig == "-") rig = ""
  # the last time's global minimum of h on the thin side: series.csv's (refined) surface dip
  xlast = xd[n]
  Tl = gam * h0 ^ 3 * t[n] / eta
  nc = block(dir "/profiles.csv", "s")          # t = 0
  if (rig != "") nr = block(rig "/profiles.csv", "r")
  for (k = 1; k <= n; k++) {
    nc = block(dir "/profiles.csv", "s"); if (rig != "") nr = block(rig "/profiles.csv", "r")
    T = gam * h0 ^ 3 * t[k] / eta
    tau = (type == "rigid") ? "" : sprintf("%.6g", 3 * mu * t[k] / eta)
    if (we[k] != "") ex = we[k]
    else if (n < 2 || w[k] == "") ex = ""
    else {
      a = (k > 1) ? k - 1 : k; c = (k < n) ? k + 1 : k
      ex = (w[a] == "" || w[c] == "") ? "" : sprintf("%.6g", (log(w[c]) - log(w[a])) / (log(t[c]) - log(t[a])))
    }
    # thickness extrema nearest the step (x = 0): first local extremum outward on each side
    i0 = 0; for (i = 1; i <= nc; i++) if (X[i] < 0) i0 = i
    sd = ""; sxd = ""
    for (i = i0; i > 1; i--) if (th(i) < th(i + 1) && th(i) <= th(i - 1)) {
      vertex(i); if (VF < h1) { sxd = sprintf("%.10g", VX); sd = sprintf("%.12g", VF) }; break }
    sb = ""; sxb = ""
    for (i = i0 + 1; i < nc; i++) if (th(i) > th(i - 1) && th(i) >= th(i + 1)) {
      vertex(i); if (VF > h1 + h2) { sxb = sprintf("%.10g", VX); sb = sprintf("%.12g", VF) }; break }
    if ("thickness_dip_m" in C) { sxd = qxd[k]; sd = qd[k]; sxb = qxb[k]; sb = qb[k] }   # series.csv's own
    xfix = xlast * (T / Tl) ^ (1 / 6)
    hfix = interp(xfix, "s", nc); hrig = (rig != "") ? interp(xfix, "r", nr) : ""
    hx = interp(xlast, "s", nc); hxr = (rig != "") ? interp(xlast, "r", nr) : ""
    printf "%s,%s,%s,%.6g,%.6g,%.6g,%s,%.6g,%s,%s,%s,%s,%s,%s,%d,%.10g,%.6g,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%.10g,%s,%s,%.6g,%s,%s,%s\n",
      set, variant, run, h1, h2, h0, (type == "rigid") ? "" : sprintf("%.6g", mu), eta, (type == "rigid") ? "" : s0,
      type, P["model.mobility"], P["model.drag"], P["model.liquid"], P["model.wall_shear"], k, t[k], T * 1e24, tau,
      w[k], ex, xd[k], hd[k], xb[k], hb[k], sxd, sd, sxb, sb, dm[k], xfix, (hfix == "") ? "" : sprintf("%.12g", hfix),
      (hrig == "") ? "" : sprintf("%.12g", hrig), (P["grid.xmax"] - P["grid.xmin"]) / P["grid.cells"],
      (hx == "") ? "" : sprintf("%.12g", hx), (hxr == "") ? "" : sprintf("%.12g", hxr), (P["initial.shape"] == "smooth_step") ? P["initial.width"] : 0
  }
}
