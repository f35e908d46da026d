# The columns each table of results/{fidelity}/tables/ guarantees: config/paper.yaml's claims
# are checked against them at parse time (granular1d.report.claims), and tests/test_pipeline.py
# checks them against the tables the quick profile writes. A step may write more columns;
# list one here before a claim reads it.
table1: [system, thermostat, paper, paper_err, ours, ours_err, z, n_replicas, sim_time, wall_s,
         block_err, avg_from_t_max, all_equilibrated, unit_speed_fraction, paper_doubtful, rms,
         T_max, t_at_T_max, rms_whole_run, scene, case]
gaussian_wall: [thermostat, paper, a, a_err, b, b_err, t_min, t_max, t_target, t_target_err,
                observed, T_end, n_replicas, t_eq, N]
fig1: [case, T_second_half]
fig2: [mean_T, mean_T_err, first_T, first_T_err, n_replicas, N, equilibrated_by_mser]
table2: [system, rho, gamma, paper_alpha, alpha, alpha_err, z, fit_t_min, fit_t_max,
         n_replicas, wall_s, fit_gt_min, fit_gt_max, gt_end, alpha_sys, slope_spread,
         err_method, window_source, case]
table2_windows: [case, rho, gamma, gt_min, gt_max, covered, alpha, alpha_err, alpha_ci68,
                 n_replicas]
table2_crossings: [rho, paper_gamma, paper_alpha, curve, curve_max, curve_max_err, gt_at_max,
                   gt_covered_max, max_window_alpha, reached, gt_cross, gt_cross_err, direction]
table2_slope: [case, rho, gamma, paper_alpha, slope_max, gt_at_max, gt_end, reached, gt_cross,
               n_replicas]
eq17: [system, N, e, alpha, alpha_err, alpha_sys, z_alpha, alpha_expected, alpha_line,
       alpha_line_err, alpha_window_Ct_min, haff_fit_t_max, C, C_err, C_eq17, ratio_to_eq17,
       ratio_err, C_haff, ratio_to_haff, eq17_holds, fit_t_min, fit_t_max, n_replicas, wall_s,
       case, alpha_free, alpha_free_err, alpha_free_sys, z_free, tau_free, tau_free_err,
       C_tau_free, free_window_Ct_min, rate_first, rate_first_err, rate_last, rate_last_err,
       speed_rate_end, speed_rate_end_err, rate_to_speeds_end, rate_to_speeds_end_err,
       alpha_last_decade, alpha_last_decade_err, gap_spread_end, gap_spread_end_err]
velocity_dist: [system, case, n_values, excess_kurtosis, bimodality_coefficient, bimodal,
                dip_depth, dip_z, T_final_mean, dip_depth_rest, dip_z_rest, replica_dip_min,
                replica_dip_min_z, replica_dip_max, replica_dip_max_z, bulk_u_rms, t_first,
                t_final, dip_depth_first, dip_z_first]
wall_particle: [thermostat]
fig4: [panel, case, e, thermostat, init, com_mean, com_err, frac_right, frac_right_err, T, T_err,
       verdict, paper_verdict, agrees, uniform, max_tenth_deviation, com_rms, com_rms_err,
       period, period_err, collision_time, period_in_collision_times, osc_ratio_to_c,
       osc_ratio_err, larger_oscillation, paper_period_in_collision_times, t_avg_start, t_end,
       drift, drift_err, steady, n_replicas, wall_s, paper_reads]
fig5: [panel, case, thermostat, gamma, N, rho, T_mean, T_err, T_err_plateau, steady, reason,
       t_steady, t_mser, t_end, drift_z, drift_rel, steady_segments, segments, paper, paper_err,
       z, right_tenth_fraction, rho_max, T_first_bin, T_last_bin, t_late, T_late, T_late_err,
       late_exponent, late_exponent_err, still_cooling, paper_says, sim_time, wall_s]
fig5_profiles: [panel, case, x, rho, rho_err, T, T_err]
fig6: [case, thermostat, gamma, N, steady, t_steady, x_min, x_max, slope, slope_err, l, l_err,
       chi2_red]
energy_loading: [case, thermostat, gamma, N, steady, t_steady, window_time, T_mean,
                 input_per_time, input_per_time_err, event, per_event, per_event_err, n_events,
                 per_contact, per_contact_err, n_contacts, dissipation_per_time,
                 dissipation_per_time_err, balance_z]
energy_loading_ratio: [gamma, steady_both, ratio_per_time, ratio_per_time_err,
                       ratio_per_time_balance, ratio_per_time_balance_err, ratio_per_event,
                       ratio_per_event_err, ratio_hit_per_contact, ratio_hit_per_contact_err,
                       paper_claim, paper_min_ratio, per_event_meets_claim]
error_vs_cost: [study, quantity, value, err]
stability: [case]
onset: [N, e, collapse_tol, n_replicas, n_collapsed, fraction, fraction_lo, fraction_hi,
        t_collapse_median, t_end, above_paper_N_min, wall_s]
onset_nmin: [collapse_tol, t_cut, is_t_end, N_half, N_half_lo, N_half_hi, bracket_lo,
             bracket_hi, mcnamara_young_N]
