# Robustness to model error: the flown vehicle's mass from 0.3 to 0.8 kg and its thrust coefficient
# kF from -30 % to +30 % of the nominal 1e-5, while lqr_hover is designed on the nominal vehicle of
# homework 4 (0.5 kg, kF = 1e-5) and flies from homework 4's start. The LQR has no integral action:
# a mass error leaves a steady altitude offset (1.52 m per kg), so success here is within 25 cm and
# 0.01 rad from t = 8 s. The onboard mixer turns u into spin rates with the nominal W (kF = 1e-5), so
# a kF error is a real thrust error, as a mass error is.
name: mass_error
scene: ../scenes/hover.yaml
controllers: [lqr_hover]
vary:
  - key: plant.vehicle.mass          # kg, what Simbody flies
    grid: {from: 0.3, to: 0.8, count: 11}
  - key: plant.vehicle.kF_scale      # factor on the nominal kF
    grid: {from: 0.7, to: 1.3, count: 13}
success: {position: 0.25, angle: 0.01, by: 8.0}
