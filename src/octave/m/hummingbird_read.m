function r = hummingbird_read (folder)
% HUMMINGBIRD_READ  Read a flight's output folder back as hummingbird_fly's struct.
%   r = hummingbird_read (folder)
%
%   folder: what `hummingbird run --out folder` (or a Python Flight.save) wrote: state.csv and
%   summary.json. r has hummingbird_fly's fields (t, x, u, ubar, sigma, outcome, message, controller,
%   summary); the numbers are the flight's to the last bit. A folder Hummingbird did not write is
%   refused with an error (hummingbird:InputError) naming the file, the line and what
%   was expected.
%   See also hummingbird_fly.
  if (nargin < 1)
    error ('hummingbird:usage', 'hummingbird_read (folder): folder is missing');
  end
  try
    r = __hummingbird__ ('read', folder);
  catch err
    % Octave names the MEX file in the message; the user called hummingbird_read.
    error (err.identifier, '%s', regexprep (err.message, '^__hummingbird__: ', 'hummingbird_read: '));
  end
  r.summary = jsondecode (r.summary);
end
