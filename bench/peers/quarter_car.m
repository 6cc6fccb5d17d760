## Test 2 of the thesis (the 5 cm bump) in GNU Octave: the passive quarter car and the
## active air-spring car under the thesis' backstepping law, integrated by ode15s (and
## ode45, when asked). The same equations as quarter_car.py and docs/model.md:
##
##   plant    Mb x2' = -Ka z - Ca z' + A (P - P0)          z = x1 - x3 (travel, + extension)
##            Mus x4' = Ka z + Ca z' - Kt (x3 - r) - A (P - P0)
##            P' = (k R T mdot - k P A z') / V,  V = V0 + A z
##   valve    mdot = direction * (Amax |u| / umax) P_up C0 phi(P_down / P_up)
##   law      backstepping [4.10-4.21] with its valve inversion, filter x3f' = -rho (x3f - x3)
##   passive  Mb x2' = -Kpas z - Ca z', Mus x4' = Kpas z + Ca z' - Kt (x3 - r)
##
## Integrated piecewise between the road's breakpoints (airsusp restarts CVODE there) and
## sampled on the 1 kHz grid t_k = k / rate. Each run is timed inside Octave (tic/toc).
##
## quarter_car (params_json, out_json, models, methods, repeats, traces_dir)
##   models  "passive,active";  methods "ode15s" or "ode15s,ode45";  traces_dir "" for none

function quarter_car (params_json, out_json, models, methods, repeats, traces_dir)
  P = model_params (jsondecode (fileread (params_json)));
  results = {};
  model_list = strsplit (models, ",");
  method_list = strsplit (methods, ",");
  for i = 1:numel (model_list)
    system = model_list{i};
    for j = 1:numel (method_list)
      method = method_list{j};
      times = zeros (1, repeats);
      cpu_times = zeros (1, repeats);
      for r = 1:repeats
        t0 = tic ();
        c0 = cputime ();
        [t, y] = simulate (P, system, method);
        s = trace_signals (P, system, t, y);
        times(r) = toc (t0);
        cpu_times(r) = cputime () - c0;
      endfor
      entry = struct ("tool", "Octave", "system", system, "method", method,
                      "times_s", times, "median_s", median (times),
                      "cpu_times_s", cpu_times, "median_cpu_s", median (cpu_times),
                      "metrics", run_metrics (system, s),
                      "max_abs_travel_m", max (abs (s.travel_m)));
      results{end + 1} = entry;
      if (! isempty (traces_dir))
        write_trace (fullfile (traces_dir, sprintf ("octave_%s_%s.csv", system, method)), s);
      endif
      fprintf (stderr, "  Octave %-6s %-8s median %.3f s of %d\n", method, system,
               median (times), repeats);
    endfor
  endfor
  fid = fopen (out_json, "w");
  fputs (fid, jsonencode (struct ("results", {results})));
  fclose (fid);
endfunction

## Parameters in SI (pressures in Pa, absolute) and the derived constants.
function P = model_params (p)
  P = p;
  P.p0 = p.atmospheric_pressure_Pa + p.sprung_mass_kg * p.gravity_m_s2 / p.effective_area_m2;
  k = p.polytropic_exponent;
  P.b_crit = (2 / (k + 1)) ^ (k / (k - 1));
  P.phi_choked = sqrt ((k - 1) / 2) * (2 / (k + 1)) ^ ((k + 1) / (2 * (k - 1)));
  P.c0 = sqrt (2 * k / (p.gas_constant_J_kgK * p.temperature_K * (k - 1)));
  P.krt = k * p.gas_constant_J_kgK * p.temperature_K;
  P.bump_a = p.bump_height_m / 2;
  P.bump_end = p.bump_start_s + 1 / p.bump_frequency_Hz;
  ## The constants of the right-hand sides as one vector: indexing it is faster in the
  ## interpreter than reading a dozen struct fields per call.
  P.c = [p.sprung_mass_kg, p.unsprung_mass_kg, p.air_spring_stiffness_N_m, p.damping_N_s_m, ...
         p.tyre_stiffness_N_m, p.effective_area_m2, P.p0, P.krt, k, p.static_volume_m3, ...
         p.c1_1_s, p.c2_1_s, p.c3_1_s, p.b3_m2_s_Pa2, p.epsilon0_1_s, p.kappa1_1_s, ...
         p.smooth_m1_m, p.smooth_m2_m, p.supply_pressure_Pa, p.atmospheric_pressure_Pa, ...
         p.max_area_m2 / p.max_command_V * P.c0, P.b_crit, P.phi_choked, ...
         P.bump_a, 2 * pi * p.bump_frequency_Hz, p.bump_start_s, p.passive_stiffness_N_m];
endfunction

## One run: segments between breakpoints, each restarted from the previous one's end.
function [times, states] = simulate (P, system, method)
  samples = floor (P.duration_s * P.sample_rate_Hz + 1e-9) + 1;
  grid = (0:samples - 1) / P.sample_rate_Hz;
  bp = [P.bump_start_s, P.bump_end];
  bp = bp(bp > 0 & bp < P.duration_s);
  edges = [0, bp, P.duration_s];
  active = strcmp (system, "active");
  if (active)
    y0 = [0; 0; 0; 0; P.p0; 0];
    atol = [P.abs_tol_position_m; P.abs_tol_velocity_m_s; P.abs_tol_position_m;
            P.abs_tol_velocity_m_s; P.abs_tol_pressure_Pa; P.abs_tol_position_m];
  else
    y0 = [0; 0; 0; 0];
    atol = [P.abs_tol_position_m; P.abs_tol_velocity_m_s; P.abs_tol_position_m;
            P.abs_tol_velocity_m_s];
  endif
  opts = odeset ("RelTol", P.rel_tol, "AbsTol", atol);
  times = [];
  states = [];
  c = P.c;
  for i = 1:numel (edges) - 1
    ta = edges(i);
    tb = edges(i + 1);
    ## Inside the bump's segment the road is the bump, elsewhere flat, also at the ends.
    bump = ta >= P.bump_start_s && tb <= P.bump_end;
    if (active)
      fun = @(t, y) active_rhs (t, y, c, bump);
    else
      fun = @(t, y) passive_rhs (t, y, c, bump);
    endif
    ## The samples after ta; a sample at ta was recorded by the previous segment (or is
    ## the initial state).
    t_eval = grid(grid > ta & grid <= tb);
    ask = [ta, t_eval];
    if (isempty (t_eval) || t_eval(end) != tb)
      ask = [ask, tb];
    endif
    ## No step limit, as CVODE and solve_ivp have none (Octave's default: a tenth of the
    ## span).
    seg_opts = odeset (opts, "MaxStep", tb - ta);
    switch (method)
      case "ode15s"
        [ts, ys] = ode15s (fun, ask, y0, seg_opts);
      case "ode45"
        [ts, ys] = ode45 (fun, ask, y0, seg_opts);
      otherwise
        error ("quarter_car: unknown method %s", method);
    endswitch
    if (abs (ts(end) - tb) > 1e-12 * max (1, tb))
      error ("quarter_car: %s stopped at t = %.6f s before %.6f s", method, ts(end), tb);
    endif
    keep = 1 + (1:numel (t_eval));
    if (i == 1 && grid(1) == ta)
      keep = [1, keep];
    endif
    times = [times, ts(keep)'];
    states = [states, ys(keep, :)'];
    y0 = ys(end, :)';
  endfor
endfunction

function r = road (t, c, bump)
  if (bump)
    r = c(24) * (1 - cos (c(25) * (t - c(26))));
  else
    r = 0;
  endif
endfunction

function dy = passive_rhs (t, y, c, bump)
  susp = -c(27) * (y(1) - y(3)) - c(4) * (y(2) - y(4));
  dy = [y(2); susp / c(1); y(4); (-susp - c(5) * (y(3) - road (t, c, bump))) / c(2)];
endfunction

function dy = active_rhs (t, y, c, bump)
  [u, filter_rate] = law (y, c);
  zeta = y(1) - y(3);
  v = y(2) - y(4);
  p = y(5);
  susp = -c(3) * zeta - c(4) * v + c(6) * (p - c(7));
  if (u == 0)
    mdot = 0;
  else
    mdot = valve_gain (sign (u), p, c) * u;
  endif
  dy = [y(2); susp / c(1); y(4); (-susp - c(5) * (y(3) - road (t, c, bump))) / c(2);
        (c(8) * mdot - c(9) * p * c(6) * v) / (c(10) + c(6) * zeta); filter_rate];
endfunction

## Mass flow per volt for a command of sign s at pressure p [kg/(s V)], and whether the
## path has a pressure drop in the direction of s.
function [gain, feasible] = valve_gain (s, p, c)
  if (s >= 0)
    other = c(19);
  else
    other = c(20);
  endif
  if (other > p)
    p_up = other; p_down = p; direction = 1;
  elseif (other < p)
    p_up = p; p_down = other; direction = -1;
  else
    gain = 0; feasible = false;
    return;
  endif
  sigma = p_down / p_up;
  k = c(9);
  if (sigma <= c(22))
    phi = c(23);
  elseif (sigma >= 1)
    phi = 0;
  else
    phi = sqrt (max (sigma ^ (2 / k) - sigma ^ ((k + 1) / k), 0));
  endif
  gain = direction * s * c(21) * p_up * phi;
  feasible = direction == s;
endfunction

## The thesis' backstepping law [4.10-4.21]: command u [V] (NaN where the inversion has no
## command) and the filter rate [m/s].
function [u, filter_rate] = law (y, c)
  mb = c(1); mus = c(2); ka = c(3); ca = c(4); kt = c(5); area = c(6);
  c1 = c(11); c2 = c(12); c3 = c(13);
  m1 = c(17); m2 = c(18);
  x1 = y(1); x2 = y(2); x3 = y(3); x4 = y(4); p = y(5); xf = y(6);
  zeta = x1 - x3;
  v = x2 - x4;
  gauge = p - c(7);
  mag = abs (zeta);
  if (mag <= m1)
    w0 = 0; w1 = 0; w2 = 0;
  else
    s = (mag - m1) / m2;
    s2 = s * s;
    w0 = s2 * s2;
    w1 = 4 * sign (zeta) * s2 * s / m2;
    w2 = 12 * s2 / (m2 * m2);
  endif
  rho = c(15) + c(16) * w0;
  rho1 = c(16) * w1;
  rho2 = c(16) * w2;
  filter_rate = -rho * (xf - x3);
  e1 = x1 - xf;
  e1_rate = x2 + rho * (zeta - e1);
  alpha1 = -c1 * e1 - rho * zeta;
  e2 = x2 - alpha1;
  alpha1_rate = -c1 * e1_rate - (rho1 * zeta + rho) * v;
  kk = mb / area;
  alpha2 = kk * (-c2 * e2 - e1 + (ka * zeta + ca * v) / mb + alpha1_rate);
  e3 = gauge - alpha2;
  g_zeta = -c1 * (rho1 * (zeta - e1) + rho) - (rho2 * zeta + 2 * rho1) * v;
  a_zeta = kk * (-c2 * (rho1 * zeta + rho) + ka / mb + g_zeta);
  a_e1 = kk * (-c2 * c1 - 1 + c1 * rho);
  a_x2 = kk * (-c2 - c1);
  a_v = kk * (ca / mb - (rho1 * zeta + rho));
  susp = -ka * zeta - ca * v + area * gauge;
  body_acc = susp / mb;
  wheel_acc0 = (-susp - kt * x3) / mus;
  alpha2_rate = a_zeta * v + a_e1 * e1_rate + a_x2 * body_acc + a_v * (body_acc - wheel_acc0);
  h3 = -a_v * kt / mus;
  p_rate = -c3 * e3 - (area / mb) * e2 - c(14) * h3 * h3 * e3 + alpha2_rate;
  mdot = ((c(10) + area * zeta) * p_rate + c(9) * p * area * v) / c(8);
  if (mdot == 0)
    u = 0;
    return;
  endif
  [gain, feasible] = valve_gain (sign (mdot), p, c);
  if (! feasible || gain == 0)
    u = NaN;
  else
    u = mdot / gain;
  endif
endfunction

function s = trace_signals (P, system, t, y)
  c = P.c;
  s.t_s = t;
  s.travel_m = y(1, :) - y(3, :);
  v = y(2, :) - y(4, :);
  if (strcmp (system, "passive"))
    s.body_accel_m_s2 = (-c(27) * s.travel_m - c(4) * v) / c(1);
  else
    s.body_accel_m_s2 = (-c(3) * s.travel_m - c(4) * v + c(6) * (y(5, :) - c(7))) / c(1);
    s.pressure_Pa_abs = y(5, :);
    u = zeros (size (t));
    for k = 1:numel (t)
      u(k) = law (y(:, k), c);
    endfor
    s.u_V = u;
  endif
endfunction

## The figures of airsusp's summary.json, the same way from the 1 kHz grid.
function m = run_metrics (system, s)
  a = s.body_accel_m_s2;
  t = s.t_s;
  integral = sum (0.5 * (a(2:end) .^ 2 + a(1:end - 1) .^ 2) .* diff (t));
  m.max_abs_body_accel_m_s2 = max (abs (a));
  m.rms_body_accel_m_s2 = sqrt (integral / (t(end) - t(1)));
  m.max_travel_m = max (s.travel_m);
  if (strcmp (system, "active"))
    m.u_min_V = min (s.u_V);
    m.u_max_V = max (s.u_V);
  endif
endfunction

function write_trace (file, s)
  names = fieldnames (s);
  data = zeros (numel (s.t_s), numel (names));
  for i = 1:numel (names)
    data(:, i) = s.(names{i})(:);
  endfor
  fid = fopen (file, "w");
  fprintf (fid, "%s\n", strjoin (names', ","));
  fprintf (fid, [repmat("%.17g,", 1, numel (names) - 1), "%.17g\n"], data');
  fclose (fid);
endfunction
