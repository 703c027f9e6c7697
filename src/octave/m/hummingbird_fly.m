function r = hummingbird_fly (scene_path, controller, duration)
% HUMMINGBIRD_FLY  Fly a Hummingbird scene in Simbody and return the flight.
%   r = hummingbird_fly (scene_path)                  the scene's own controller (controller.plugin)
%   r = hummingbird_fly (scene_path, 'pd_hover')      a plugin by name or .so path, the scene's config
%   r = hummingbird_fly (scene_path, @(t, x, ref) ubar)   a function handle as the controller
%   r = hummingbird_fly (scene_path, controller, duration)  simulation.duration for this flight (s)
%
%   scene_path: a scene file; a relative path that is not there is looked for among the shipped
%   scenes, so 'scenes/hover.yaml' works from any folder.
%   The handle gets t (s), x (12x1: o in m, frame 0, z down; theta = ZYX angles in rad; v in m/s,
%   frame 0; w in rad/s, frame 1) and ref, the scene's reference at t: a struct with o, v, a, jerk,
%   snap (3x1) and yaw, yaw_rate, yaw_acceleration. It returns ubar, 4 numbers (u1, u2, u3 in N m,
%   u4 in N), bounded by the mixer. It is called on Octave's own thread only. An error in it ends
%   the flight as outcome 'controller_error', r.message holding Octave's message; Ctrl-C stops the
%   flight and then interrupts the caller as Ctrl-C does.
%
%   r: t (Nx1, s), x (Nx12), u, ubar, sigma (Nx4: input held, ubar asked, rotor speeds in rad/s),
%   outcome ('completed', 'diverged', 'controller_error', 'interrupted', 'crashed'), message,
%   controller and summary (summary.json's content as a struct).
%   Bad input raises hummingbird:InputError naming the file, key and line.
%   See also hummingbird_analyze, hummingbird_read.
  if (nargin < 1)
    error ('hummingbird:usage', 'hummingbird_fly (scene_path, controller, duration): scene_path is missing');
  end
  if (nargin < 2)
    controller = [];
  end
  if (nargin < 3)
    duration = [];
  end
  try
    r = __hummingbird__ ('fly', scene_path, controller, duration);
  catch err
    % Octave names the MEX file in the message; the user called hummingbird_fly.
    error (err.identifier, '%s', regexprep (err.message, '^__hummingbird__: ', 'hummingbird_fly: '));
  end
  r.summary = jsondecode (r.summary);
end
