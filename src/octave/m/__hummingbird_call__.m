function [ubar, message] = __hummingbird_call__ (f, t, x, ref)
% One call of a hummingbird_fly controller handle, made by the MEX gateway at every control sample:
% ubar = f (t, x, ref), or ubar = [] and the error's message with where it happened, so that the
% flight ends as controller_error in Octave's own words. Not for direct use.
  message = '';
  try
    ubar = f (t, x, ref);
  catch err
    ubar = [];
    message = err.message;
    for k = 1:numel (err.stack)
      s = err.stack(k);
      if (strcmp (s.name, '__hummingbird_call__'))
        break;
      end
      message = sprintf ('%s\n    in %s at line %d', message, s.name, s.line);
    end
  end
end
