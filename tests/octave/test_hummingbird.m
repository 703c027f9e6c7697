% The Octave front end's tests (ctest octave_api): hummingbird_fly, hummingbird_analyze and
% hummingbird_read against the command line, a function handle against the plugin it reimplements,
% errors, the reference struct. Each check prints "ok - NAME" or "FAIL - NAME: why"; the script exits
% 1 after any failure. Environment: HB_BUILD (the build tree, whose octave/ is on the path) and
% HB_SOURCE (the source tree); run from a scratch folder.
1;

function check (name, ok, why)
  global hb_failures
  if (ok)
    printf ('ok - %s\n', name);
  else
    printf ('FAIL - %s: %s\n', name, why);
    hb_failures(end+1) = {name};
  end
end

% The largest |a - b| over all elements, Inf when the sizes differ.
function d = maxdiff (a, b)
  if (! isequal (size (a), size (b)))
    d = Inf;
  else
    d = max ([0; abs(a(:) - b(:))]);
  end
end

% lqr_hover again: ubar = u_hover - Kd (x - x_des(t)), x_des from the reference, yaw wrapped.
function ubar = lqr_again (a, x, ref)
  x_des = [ref.o; ref.yaw; 0; 0; ref.v; 0; 0; ref.yaw_rate];
  e = x - x_des;
  e(4) = e(4) - 2 * pi * round (e(4) / (2 * pi));
  ubar = a.u_hover - a.Kd * e;
end

% Keeps every reference the flight hands over; returns hover thrust.
function ubar = keep_ref (t, x, ref)
  global hb_refs
  hb_refs(end+1) = struct ('t', t, 'o', ref.o, 'v', ref.v, 'yaw', ref.yaw);
  ubar = [0; 0; 0; 0.5 * 9.81];
end

function ubar = fail_after (t, x, ref, a)
  if (t >= 0.5)
    error ('test:boom', 'boom at t = %g', t);
  end
  ubar = a.u_hover;
end

% The error a call raises, as a struct with identifier and message ('' when none).
function err = error_of (f)
  err = struct ('identifier', '', 'message', '');
  try
    f ();
  catch e
    err = struct ('identifier', e.identifier, 'message', e.message);
  end
end

global hb_failures hb_refs
hb_failures = {};
build = getenv ('HB_BUILD');
source = getenv ('HB_SOURCE');
cli = fullfile (build, 'hummingbird');
hover_yaml = fullfile (source, 'scenes', 'hover.yaml');

% 1. Hover, bit for bit the command line's state.csv (whose sha256 is the shipped one).
out = fullfile (pwd, 'octave_hover');
[rc, text] = system (sprintf ('"%s" run "%s" --out "%s" --no-frames --no-movie --no-plots --quiet', cli, hover_yaml, out));
check ('the CLI flew hover', rc == 0, text);
want_sha = strtok (fileread (fullfile (source, 'tests', 'data', 'hover_state_csv.sha256')));
check ('the CLI state.csv is the shipped hover bits', strcmp (hash ('sha256', fileread (fullfile (out, 'state.csv'))), want_sha), 'sha256 differs');
csv = dlmread (fullfile (out, 'state.csv'), ',', 1, 0);
r = hummingbird_fly ('scenes/hover.yaml');
check ('hover completed', strcmp (r.outcome, 'completed') && size (r.x, 1) == 1001, r.outcome);
check ('hover x is state.csv bit for bit', isequal (r.x, csv(:, 2:13)), sprintf ('max |diff| %g', maxdiff (r.x, csv(:, 2:13))));
check ('hover t, u, sigma, ubar are state.csv bit for bit', isequal (r.t, csv(:, 1)) && isequal (r.u, csv(:, 14:17)) ...
       && isequal (r.sigma, csv(:, 18:21)) && isequal (r.ubar, csv(:, 22:25)), 'a column differs');
bumped = r.x;
bumped(end, 3) += eps (bumped(end, 3));
check ('the comparison sees one ulp', ! isequal (bumped, csv(:, 2:13)), 'a one-ulp change passed');
ne = r.summary.provenance.numeric_environment;
check ('Simbody''s LAPACK calls bind to the static reference copy', strcmp (ne.lapack_calls, 'linked statically'), ne.lapack_calls);
printf ('# Octave loaded: %s\n', ne.lapack);

% 2. A function handle that reimplements lqr_hover is the plugin's flight to 1e-12.
a = hummingbird_analyze ('scenes/hover.yaml');
h = hummingbird_fly ('scenes/hover.yaml', @(t, x, ref) lqr_again (a, x, ref));
final = maxdiff (h.x(end, :), r.x(end, :));
whole = maxdiff (h.x, r.x);
printf ('# handle - plugin: final state %.3g, whole flight %.3g\n', final, whole);
check ('the handle flies lqr_hover''s flight', strcmp (h.outcome, 'completed') && final <= 1e-12 && whole <= 1e-12, ...
       sprintf ('final %g whole %g', final, whole));
check ('the handle is named in the summary', strncmp (h.summary.controller, 'octave:@(t, x, ref)', 19), h.summary.controller);
b = a;
b.Kd(4, 3) *= 1 + 1e-6;
off = hummingbird_fly ('scenes/hover.yaml', @(t, x, ref) lqr_again (b, x, ref));
check ('the 1e-12 comparison sees a gain 1e-6 off', maxdiff (off.x, r.x) > 1e-12, sprintf ('%g', maxdiff (off.x, r.x)));

% 3. An error in the handle ends the flight as controller_error with Octave's message.
e = hummingbird_fly ('scenes/hover.yaml', @(t, x, ref) fail_after (t, x, ref, a));
check ('an error in the handle is controller_error', strcmp (e.outcome, 'controller_error'), e.outcome);
check ('with Octave''s message and where', ! isempty (strfind (e.message, 'boom at t = 0.5')) ...
       && ! isempty (strfind (e.message, 'fail_after')) && ! isempty (strfind (e.message, 'at t = 0.5 s')), e.message);
check ('the samples before the error are kept', numel (e.t) == 50 && abs (e.t(end) - 0.49) < 1e-12 && isequal (e.x(1, :), r.x(1, :)), ...
       sprintf ('%d samples', numel (e.t)));
check ('summary.json says so', strcmp (e.summary.status, 'controller_error'), e.summary.status);
w = hummingbird_fly ('scenes/hover.yaml', @(t, x, ref) [1 2 3]);
check ('a ubar of 3 numbers is refused', strcmp (w.outcome, 'controller_error') && ! isempty (strfind (w.message, '1x3 double')), w.message);

% 4. hummingbird_analyze: the numbers of `hummingbird analyze --json`.
[rc, text] = system (sprintf ('"%s" analyze "%s" --json', cli, hover_yaml));
j = jsondecode (text);
check ('analyze''s JSON is the CLI''s text', rc == 0 && strcmp (strtrim (a.json), strtrim (text)), 'the texts differ');
names = {'W', 'Ac', 'Bc', 'Ad', 'Bd', 'Kd'};
worst = 0;
for k = 1:numel (names)
  worst = max (worst, maxdiff (a.(names{k}), j.(names{k})) / max (1, max (abs (j.(names{k})(:)))));
end
worst = max (worst, abs (a.det_W - j.det_W) / abs (j.det_W));
check ('W, det_W, Ac, Bc, Ad, Bd, Kd are the CLI''s', worst <= 1e-15, sprintf ('relative %g', worst));
check ('Kd is 4x12, Ad 12x12, Bd 12x4', isequal (size (a.Kd), [4 12]) && isequal (size (a.Ad), [12 12]) && isequal (size (a.Bd), [12 4]), 'sizes');
check ('det_W is the homework''s', abs (a.det_W - j.det_W) <= 1e-12 * abs (j.det_W) && a.det_W != 0, sprintf ('%g', a.det_W));

% 5. hummingbird_read of the CLI's folder is hummingbird_fly's struct.
q = hummingbird_read (out);
same = isequal (q.t, r.t) && isequal (q.x, r.x) && isequal (q.u, r.u) && isequal (q.ubar, r.ubar) && isequal (q.sigma, r.sigma);
check ('read() of the CLI folder equals fly()', same && strcmp (q.outcome, r.outcome) && strcmp (q.controller, r.controller), 'differs');
check ('read() decodes summary.json', q.summary.samples == 1001 && strcmp (q.summary.status, 'completed'), 'summary');
mkdir ('not_ours');
fid = fopen ('not_ours/state.csv', 'w'); fputs (fid, "a,b\n1,2\n"); fclose (fid);
fid = fopen ('not_ours/summary.json', 'w'); fputs (fid, '{"status": "completed"}'); fclose (fid);
err = error_of (@() hummingbird_read ('not_ours'));
check ('read() refuses a folder Hummingbird did not write', strcmp (err.identifier, 'hummingbird:InputError') ...
       && ! isempty (strfind (err.message, 'not_ours/summary.json: controller: expected a string')), err.message);
copyfile (fullfile (out, 'summary.json'), 'not_ours/summary.json');
err = error_of (@() hummingbird_read ('not_ours'));
check ('... and a state.csv of other columns', ! isempty (strfind (err.message, 'not_ours/state.csv:1: expected the header t,o1')), err.message);
err = error_of (@() hummingbird_read ('no_such_folder'));
check ('... and a folder that is not there', ! isempty (strfind (err.message, 'no_such_folder')), err.message);

% 6. A bad scene path, a bad scene: an error naming the file (and the key and line).
err = error_of (@() hummingbird_fly ('no/such/scene.yaml'));
check ('a bad scene path names the file', strcmp (err.identifier, 'hummingbird:InputError') ...
       && ! isempty (strfind (err.message, 'no/such/scene.yaml')), err.message);
fid = fopen ('bad.yaml', 'w'); fputs (fid, strrep (fileread (hover_yaml), 'dt: 0.01', 'dt: -1')); fclose (fid);
err = error_of (@() hummingbird_fly ('bad.yaml'));
check ('a bad key names the file, key and line', ! isempty (strfind (err.message, 'bad.yaml')) ...
       && ! isempty (strfind (err.message, 'simulation.dt')) && ! isempty (regexp (err.message, 'bad.yaml:\d+', 'once')), err.message);
err = error_of (@() hummingbird_analyze ('no/such/scene.yaml'));
check ('analyze: a bad scene path names the file', ! isempty (strfind (err.message, 'no/such/scene.yaml')), err.message);
err = error_of (@() hummingbird_fly ('scenes/hover.yaml', 'no_such_plugin'));
check ('an unknown plugin is a PluginLoadError', strcmp (err.identifier, 'hummingbird:PluginLoadError'), err.identifier);
p = hummingbird_fly ('scenes/hover.yaml', 'pd_hover', 1);
check ('a plugin by name, with a duration', strcmp (p.controller, 'pd_hover') && numel (p.t) == 101, p.controller);

% 7. The reference reaches the handle: scenes/circle.yaml's o = (cos(2 pi t / 6), sin(2 pi t / 6), -1).
hb_refs = struct ('t', {}, 'o', {}, 'v', {}, 'yaw', {});
c = hummingbird_fly ('scenes/circle.yaml', @keep_ref, 2);
t = [hb_refs.t]';
o = [hb_refs.o]';
v = [hb_refs.v]';
w = 2 * pi / 6;
circle = [cos(w * t), sin(w * t), -ones(size (t))];
check ('every sample handed ref', numel (t) == numel (c.t) && isequal (t, c.t), sprintf ('%d refs, %d samples', numel (t), numel (c.t)));
check ('ref.o is the circle', maxdiff (o, circle) <= 1e-12, sprintf ('%g', maxdiff (o, circle)));
check ('ref.v is its derivative', maxdiff (v, w * [-sin(w * t), cos(w * t), zeros(size (t))]) <= 1e-12, 'v');
check ('ref.o is not the start point (the check can fail)', maxdiff (o, repmat ([1 0 -1], numel (t), 1)) > 0.5, 'constant');
check ('the ref struct has every field', all (isfield (hb_refs(1), {'o', 'v', 'yaw'})), 'fields');

if (isempty (hb_failures))
  printf ('octave_api: all passed\n');
else
  printf ('octave_api: %d FAILED: %s\n', numel (hb_failures), strjoin (hb_failures, ', '));
  exit (1);
end
