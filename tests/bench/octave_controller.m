% The cost of an Octave controller: a 10 s hover flight (scenes/hover.yaml, 1001 samples) flown with
% lqr_hover written as an Octave function handle (Kd from hummingbird_analyze) against the same
% flight with the C++ plugin, both from Octave.
% Paired runs in one process, alternating which goes first; prints each side's median wall time and
% the ratio of the medians (target: at most 3). The two flights are checked to agree to 1e-12.
% Run: octave-cli --no-gui -q --eval "addpath('build/octave'); runs = 10; source('tests/bench/octave_controller.m')"
if (! exist ('runs', 'var'))
  runs = 10;
end
a = hummingbird_analyze ('scenes/hover.yaml');
handle = @(t, x, ref) a.u_hover - a.Kd * (x - a.x_hover);
hummingbird_fly ('scenes/hover.yaml');            % warm up: plugin loaded, caches filled
hummingbird_fly ('scenes/hover.yaml', handle);
plugin_s = zeros (runs, 1);
handle_s = zeros (runs, 1);
for i = 1:runs
  for side = (mod (i, 2) == 1) * [1 2] + (mod (i, 2) == 0) * [2 1]
    tic;
    if (side == 1)
      p = hummingbird_fly ('scenes/hover.yaml');
      plugin_s(i) = toc;
    else
      h = hummingbird_fly ('scenes/hover.yaml', handle);
      handle_s(i) = toc;
    end
  end
end
if (max (abs (h.x(:) - p.x(:))) > 1e-12)
  error ('octave_controller: the handle''s flight is not the plugin''s');
end
printf ('10 s hover, %d paired runs: C++ plugin %.1f ms, Octave handle %.1f ms (medians); ratio %.3f\n', ...
        runs, 1e3 * median (plugin_s), 1e3 * median (handle_s), median (handle_s) / median (plugin_s));
