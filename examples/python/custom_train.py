#!/usr/bin/env python3
"""A custom train built in Python: ICE 2 sets of 2 to 12 coaches between their two power cars, from the
vehicle presets (docs/trains.md), as multibody vehicles over a 20 m deck at 160 km/h.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/custom_train.py

The train is MODEL.json's inline form {"name", "source", "vehicles": [...]}, built as a dict: a preset
name per vehicle, {"preset": ..., "repeat": n} for n identical ones. The full ICE 2 preset is
power car + 12 coaches + power car; the shorter sets show how the deck's peak acceleration and the coaches'
car-body acceleration change with the train's length.
"""
import viaduct

MODEL = {
    "name": "20 m deck, a custom ICE 2 set at 160 km/h",
    "bridge": {"spans_m": [20.0], "EI_Nm2": 2.0e10, "mass_kg_per_m": 15000, "damping_ratio": 0.01, "element_m": 0.5},
    # The approach is longer than one period of the slowest vehicle mode at 160 km/h (about 70 m, the
    # engine's warning): the entry transient has decayed before the bridge.
    "track": {"preset": "zhai2004", "approach_m": 80, "after_m": 10, "rail_element_m": 0.2},
    "speed_kmh": 160,
    "solver": {"dt_s": 0.0009},  # 5 steps per 0.2 m rail element at 160 km/h (docs/interaction.md)
    "outputs": {"sections_m": [10.0]},
}


def ice2_set(coaches):
    return {
        "name": f"ICE 2, {coaches} coaches",
        "source": "ICE2_power_car and ICE2_coach presets (Doménech, Museros & Martínez-Rodrigo 2014; docs/trains.md)",
        "vehicles": ["ICE2_power_car", {"preset": "ICE2_coach", "repeat": coaches}, "ICE2_power_car"],
    }


def main():
    print(f"{'coaches':>7} {'vehicles':>8} {'deck max|a| m/s²':>17} {'coach max b_v m/s²':>19}  warnings")
    for coaches in (2, 4, 8, 12):
        model = dict(MODEL, train=ice2_set(coaches))
        s = viaduct.simulate(model, history=False).summary
        deck = s["sections"][0]["max_abs_acceleration_ms2"]
        coach = max(v["max_abs_body_acceleration_ms2"] for v in s["vehicles"] if v["name"] == "ICE2_coach")
        print(f"{coaches:7d} {len(s['vehicles']):8d} {deck:17.4f} {coach:19.4f}  {len(s['warnings'])}")
        assert len(s["vehicles"]) == coaches + 2


if __name__ == "__main__":
    main()
