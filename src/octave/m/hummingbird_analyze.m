function a = hummingbird_analyze (scene_path)
% HUMMINGBIRD_ANALYZE  Homework problems 1, 3 and 4 for a scene's vehicle, as matrices.
%   a = hummingbird_analyze (scene_path)
%
%   a: W (4x4, u = W s), W_inv, det_W; the hover point x_hover (12x1), u_hover, s_hover, sigma_hover
%   (4x1); the linearization Ac (12x12), Bc (12x4); its discretization with the control period dt,
%   Ad, Bd; the dlqr gain Kd (4x12, ubar = u_hover - Kd (x - x_hover)) with the Riccati solution P and
%   the weights Qd, Rd (from the scene's lqr_hover config, else the defaults); json, the text of
%   `hummingbird analyze --json`.
%   See also hummingbird_fly.
  if (nargin < 1)
    error ('hummingbird:usage', 'hummingbird_analyze (scene_path): scene_path is missing');
  end
  try
    a = __hummingbird__ ('analyze', scene_path);
  catch err
    % Octave names the MEX file in the message; the user called hummingbird_analyze.
    error (err.identifier, '%s', regexprep (err.message, '^__hummingbird__: ', 'hummingbird_analyze: '));
  end
end
