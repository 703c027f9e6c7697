% Homework problem 4 in Octave: the hover LQR designed with octave-control's dlqr, flown in Simbody.
%  1 take Ad, Bd (and the weights Qd, Rd) of the hover scene from hummingbird_analyze;
%  2 design Kd with dlqr (pkg load control);
%  3 fly Kd as a function handle, ubar = u_hover - Kd (x - x_hover), yaw's difference wrapped;
%  4 check it is lqr_hover's flight (the plugin's Kd, SLICOT's) to 1e-12 in the final state.
% Run from anywhere: octave-cli examples/octave/homework4.m (finds build/octave beside it), or after
% addpath('build/octave'). Raises an error when the check fails (a ctest: octave_example_homework4).
if (exist ('hummingbird_fly') != 2)
  addpath (fullfile (fileparts (mfilename ('fullpath')), '..', '..', 'build', 'octave'));
end
pkg load control

a = hummingbird_analyze ('scenes/hover.yaml');
Kd = dlqr (a.Ad, a.Bd, a.Qd, a.Rd);
printf ('Kd (dlqr) - Kd (lqr_hover''s SLICOT): max |difference| = %.3g\n', max (abs (Kd(:) - a.Kd(:))));
printf ('largest |eigenvalue| of Ad - Bd Kd: %.6f\n', max (abs (eig (a.Ad - a.Bd * Kd))));

function ubar = hover_lqr (x, Kd, x_hover, u_hover)
  e = x - x_hover;
  e(4) = e(4) - 2 * pi * round (e(4) / (2 * pi));
  ubar = u_hover - Kd * e;
end

mine = hummingbird_fly ('scenes/hover.yaml', @(t, x, ref) hover_lqr (x, Kd, a.x_hover, a.u_hover));
plugin = hummingbird_fly ('scenes/hover.yaml');   % controller.plugin: lqr_hover
final = max (abs (mine.x(end, :) - plugin.x(end, :)));
whole = max (abs (mine.x(:) - plugin.x(:)));
printf ('final state: handle - lqr_hover: max |difference| = %.3g (whole flight %.3g)\n', final, whole);
printf ('final o = (%.3g, %.3g, %.3g) m after %g s; outcome %s, settled at t = %g s\n', ...
        mine.x(end, 1:3), mine.t(end), mine.outcome, mine.summary.target.settle_time);
if (! (strcmp (mine.outcome, 'completed') && strcmp (plugin.outcome, 'completed') && final <= 1e-12))
  error ('homework4: FAILED (expected the same flight as lqr_hover to 1e-12)');
end
