$schema: "https://json-schema.org/draft/2020-12/schema"
title: stickslip run (the paper's setup or a scan)
description: >
  One run of the pipeline. config/config.yaml is the paper's run; every file
  under config/scans/ is a scan with the same schema, merged onto it. Each
  key's description here is its documentation: the configuration reference
  of the docs is written from this file.
type: object
additionalProperties: false
properties:
  max_cpu_hours:
    description: >
      Largest estimated cost of a call, in CPU-hours: a call whose jobs
      would take more (the CPU-hours of the plan printed at the start of
      every call, at the rates the package assumes) is refused before any
      job. A call whose grids hold more than 100000 points is refused
      whatever this says: cut such a study into scans. Read from the call's config (config/config.yaml, a --configfile, or
      --config max_cpu_hours=N); raise it to confirm a large run.
    type: number
    exclusiveMinimum: 0
    default: 48
  batch_seconds:
    description: >
      Least estimated seconds of simulation in each simulate job (a batch of
      points, run in one process). A call makes as many batches as cores (or
      cluster jobs) times the largest k that leaves each batch this much,
      never more batches than points; with less work, one batch per core
      locally, and on a cluster as many as hold this much each (at least
      one). Unset: 60 on a local executor, 600 on a cluster. Read from the
      call's config (a --configfile, or --config batch_seconds=N). It changes
      no result.
    type: number
    exclusiveMinimum: 0
  scan:
    description: >
      Command line only (snakemake --config scan=NAME): run the scan
      config/scans/NAME.yaml instead of the paper's run; "all" runs every
      shipped scan. A name, not a path.
    type: string
  name:
    description: >
      Name of the run; its products go to results/<name>/. A scan's defaults
      to its file name; a --configfile of your own should set one.
    type: string
    pattern: "^[a-z0-9][a-z0-9_-]*$"
    default: paper
  description:
    description: >
      One line on what the run is for, shown as written in its summary and
      report (a line break inside it is refused). Not inherited by a scan.
    type: string
    default: ""
  stream:
    description: >
      Force stream version: which exact sampler turns the replicas' random
      numbers into force nodes. 1, what a run without the key gets: each
      family's own exact sampler, as every result made before version 2. 2:
      one exact table-driven sampler for every family, faster;
      config/config.yaml sets it, so every shipped run and every scan or
      --configfile merged onto it uses it. The two give different numbers
      from the same seed, so the version is part of every point's name
      (_stream2 after the seed; nothing for 1) and of its seed derivation,
      and points of the two are never mixed. No default is filled in, so
      that a run without the key keeps its configuration as it was.
    type: integer
    enum: [1, 2]
  grid:
    description: >
      The parameter grid: each key is a list of values along one axis, and
      every combination of values is one point, simulated once and stored
      under results/points/ by its parameters (shared between runs). The
      points that differ only in T' form a curve, fitted on its own; axes
      with more than one value become dimensions of the run's dataset.
    type: object
    additionalProperties: false
    default: {}
    properties:
      T:
        description: >-
          Mean rescaled tangential forces T' = T/(mu <P>), each in [0, 1):
          at T' >= 1 the particle accelerates without bound (no steady state).
        type: array
        minItems: 1
        items: {type: number, minimum: 0, exclusiveMaximum: 1}
        default: [0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95]
      mu:
        description: >-
          Particle-wall friction coefficients mu, each in [1e-6, 1e6] (beyond,
          the time integrals of V'^2 overflow; below, they approach
          underflow). The paper does not state mu; the paper's run takes
          mu = mu_2 = tan 32.76 deg of Jop et al.'s glass beads.
        type: array
        minItems: 1
        items: {type: number, minimum: 1.0e-6, maximum: 1000000}
        default: [0.6438]
      distribution:
        description: >
          Distributions of the fluctuating force's nodes, by label: each label
          is one curve. The mapping merges by label when a scan or a
          --configfile is merged onto config/config.yaml (null removes an
          inherited label).
        type: object
        minProperties: 1
        propertyNames:
          description: >-
            a label names the distribution's files: letters, digits and _ . + -
          pattern: "^[A-Za-z0-9_.+-]+$"
        additionalProperties:
          description: >
            One distribution spec: {family: NAME, <the family's parameters>,
            truncate: [f_min, f_max], normalisation}. The family checks its
            own parameters and names the key of a bad one; `stickslip
            distributions` lists the families and their defaults. The spec is
            one value: a scan that sets a label replaces its whole spec.
          type: object
          required: [family]
          properties:
            family:
              description: >-
                The family: mueth (the paper's), exponential, uniform, gamma,
                halfnormal, constant or empirical (a density built from your
                own force data); `stickslip distributions` lists them with
                their parameters.
              type: string
            truncate:
              description: >-
                [f_min, f_max]: keep the forces in this window, in units of
                the untruncated unit-mean distribution, either bound null (0
                or infinity); the truncated distribution is rescaled to unit
                mean again. A lower cut-off gives a yield stress.
              type: array
              minItems: 2
              maxItems: 2
              items: {type: [number, "null"]}
            normalisation:
              description: >
                unit-mean (the default: the nodes rescaled to unit mean, so T'
                = 1 is the Coulomb limit) or as-written (the density as
                written, P' = f: the paper's "P_ave" read as the unit of f
                rather than the mean). Both draw the same raw variates from
                the same seed.
              type: string
              enum: [unit-mean, as-written]
            a:
              description: >-
                mueth: the density's prefactor a (only its normalisation;
                the normalised law does not depend on it).
              type: number
              exclusiveMinimum: 0
            b:
              description: >-
                mueth: the depth b of the density's dip at small forces (1:
                the density vanishes at 0).
              type: number
              minimum: 0
              maximum: 1
            beta:
              description: >-
                mueth: the exponential decay rate beta. Below 1e-100 the
                law's moments overflow; above 100 their quadrature misses
                the density's narrow peak.
              type: number
              minimum: 1.0e-100
              maximum: 100
            low:
              description: >-
                uniform: the lower end of the forces; the unit-mean law
                depends only on low/high.
              type: number
              minimum: 0
              maximum: 1.0e+100
            high:
              description: >-
                uniform: the upper end of the forces, above low; within 1e-100
                and 1e100 its cube, which the moments take, stays a normal
                double.
              type: number
              minimum: 1.0e-100
              maximum: 1.0e+100
            k:
              description: >-
                gamma: the shape k; the unit-mean law's variance is 1/k.
                Above 1e5 the density loses more than 1e-9 of itself to
                rounding; below 1e-6 almost every force is below the
                smallest double.
              type: number
              minimum: 1.0e-6
              maximum: 100000
        default:
          mueth: {family: mueth, a: 3.0, b: 0.75, beta: 1.5}
      fluctuating:
        description: >-
          Which force fluctuates: P, the normal force (the paper), or T, the
          tangential force, whose nodes then give T'(t) = T' x node while P' = 1.
        type: array
        minItems: 1
        items: {type: string, enum: [P, T]}
        default: [P]
      integrator:
        description: >-
          How the equation of motion is integrated: exact (event-driven, no
          time step) or euler-<dt>, forward Euler with step dt in t', rounded
          so that steps end on the force nodes (a reading of the paper's
          unstated method; it costs about tau/dt steps per interval).
        type: array
        minItems: 1
        items: {type: string, pattern: "^(exact|euler-[0-9.e+-]+)$"}
        default: [exact]
      tau:
        description: >-
          Rearrangement times between force nodes, in relaxation times
          sqrt(m d/<P>) (1 in the paper), each in [1e-6, 1e6] (beyond, the
          time integrals of V'^2 overflow; below, they approach underflow).
        type: array
        minItems: 1
        items: {type: number, minimum: 1.0e-6, maximum: 1000000}
        default: [1.0]
      intervals:
        description: >-
          Rearrangement intervals averaged over per replica, after the
          burn-in; the standard errors shrink as one over its square root.
        type: array
        minItems: 1
        items: {type: integer, minimum: 1}
        default: [4000000]
      burn_in:
        description: Leading intervals discarded per replica (each replica starts at rest).
        type: array
        minItems: 1
        items: {type: integer, minimum: 0}
        default: [1000]
      replicas:
        description: >-
          Independent replicas per point, at least 2: the standard errors and
          the bootstrap intervals come from their spread. Groups of up to 16
          are integrated side by side.
        type: array
        minItems: 1
        items: {type: integer, minimum: 2}
        default: [16]
      seed:
        description: >-
          Base seeds, each in [0, 2**63 - 1] (stored as 64-bit NetCDF
          attributes). A replica's forces derive from (seed, distribution,
          replica) and the run's stream only, so every T' and mu of a replica
          sees the same forces.
        type: array
        minItems: 1
        items: {type: integer, minimum: 0, maximum: 9223372036854775807}
        default: [20080101]
  simulate:
    description: How the simulate jobs run, not what they compute (no point depends on it).
    type: object
    additionalProperties: false
    default: {}
    properties:
      threads:
        description: >-
          Threads of each simulate job (a batch of points, one after
          another): a point's replicas run on them in parallel, bit-identical
          to one thread. Each thread integrates up to 16 replicas side by
          side, so threads pay off only with more replicas than that. The rule
          takes the largest value over the runs of a call; Snakemake caps it
          at --cores, on SLURM it is the job's --cpus-per-task, and snakemake
          --set-threads simulate=N overrides it for one call.
        type: integer
        minimum: 1
        default: 1
  fit:
    description: >-
      The fits of the paper's laws to each curve (eq1, eq2, the Navier slip
      length), with 95 % replica-bootstrap intervals.
    type: object
    additionalProperties: false
    default: {}
    properties:
      T_min:
        description: Smallest T' the fits use (at least three points must lie in [T_min, T_max]).
        type: number
        minimum: 0
        exclusiveMaximum: 1
        default: 0.0
      T_max:
        description: Largest T' the fits use.
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
        default: 0.999
      bootstrap:
        description: Bootstrap resamples of the replicas for the fits' 95 % intervals.
        type: integer
        minimum: 20
        default: 1000
      seed:
        description: Seed of the fits' bootstrap, in [0, 2**63 - 1].
        type: integer
        minimum: 0
        maximum: 9223372036854775807
        default: 0
      estimator:
        description: >-
          Estimator of <V'> and theta' the fits use: time (time averages over
          the run), nodes (V' sampled at the force nodes, once per
          rearrangement) or sliding (averages over the time spent sliding).
          One simulation gives all three, so changing it reruns the fits, not
          the simulations.
        type: string
        enum: [time, nodes, sliding]
        default: time
      mu_s:
        description: >
          mu_s of the mu(I) rheology, mu(I) = mu_s + (mu_2 - mu_s)/(I0/I + 1)
          with the pressure-based I = gamma_dot d/sqrt(sigma/rho_s): the mu(I)
          of the fits' Navier reading (the yield T'_Y = mu_s/mu of the
          fixed-yield Navier fit, figure 4) and of the flows' bulk (flows.*),
          one rheology for both. Must be below mu_2. null: Jop et al.'s glass
          beads, tan 20.9 deg.
        type: [number, "null"]
        exclusiveMinimum: 0
        default: null
      mu_2:
        description: >-
          mu_2 of the mu(I) rheology (see mu_s): of the fits' Navier reading
          (figure 4) and of the flows' bulk. Must be above mu_s. null: Jop et
          al.'s glass beads, tan 32.76 deg.
        type: [number, "null"]
        exclusiveMinimum: 0
        default: null
      I0:
        description: >-
          I0 of the mu(I) rheology (see mu_s), in the pressure-based I: of the
          flows' bulk and of the slip length a solver imposes, lambda/d =
          k/(I0 sqrt(pi d^2/(6 A))), from the paper's Navier constant k (which
          it calls lambda/d; fits.nc and wall_law.nc give it at A = d^2,
          <P> = sigma_n d^2). null: Jop et al.'s glass beads, 0.279.
        type: [number, "null"]
        exclusiveMinimum: 0
        default: null
  trace:
    description: The short trajectory of figure 2, at the first value of every grid axis but T'.
    type: object
    additionalProperties: false
    default: {}
    properties:
      T:
        description: The T' of the trajectory.
        type: number
        minimum: 0
        exclusiveMaximum: 1
        default: 0.5
      intervals: {description: "Rearrangement intervals shown.", type: integer, minimum: 1, maximum: 1000, default: 12}
      burn_in: {description: "Intervals run before those shown (from rest).", type: integer, minimum: 0, default: 1000}
      replica: {description: "The replica whose forces drive it, in [0, 2**63 - 1].", type: integer, minimum: 0, maximum: 9223372036854775807, default: 0}
      samples_per_interval: {description: "Times per interval at which V'(t) is evaluated exactly (the event times are added).", type: integer, minimum: 2, maximum: 10000, default: 400}
      phases:
        description: >-
          The long trajectories of the figures phase_durations and
          sliding_velocity (results/<run>/phases.nc): at each of a few T',
          the durations of the stuck and sliding periods, from the exact
          stick and restart times, and V' while sliding, sampled uniformly in
          time, on the forces of the trace's replica.
        type: object
        additionalProperties: false
        default: {}
        properties:
          T:
            description: The T' values.
            type: array
            minItems: 1
            maxItems: 8
            items: {type: number, minimum: 0, exclusiveMaximum: 1}
            default: [0.2, 0.5, 0.8]
          intervals: {description: "Rearrangement intervals recorded at each T'.", type: integer, minimum: 100, maximum: 1000000, default: 20000}
          samples_per_interval: {description: "Times per interval at which V' is sampled for its distribution while sliding.", type: integer, minimum: 1, maximum: 1000, default: 20}
  forces:
    description: >-
      The force tables (results/<run>/forces/<label>.nc: pdf, cdf, moments)
      and the histogram of a large sample of each distribution, drawn with
      the simulation's sampler, of the figure "forces".
    type: object
    additionalProperties: false
    default: {}
    properties:
      sample_size: {description: "Forces drawn for the histogram.", type: integer, minimum: 1000, default: 1000000}
      bins: {description: "Histogram bins on [0, f_max].", type: integer, minimum: 10, maximum: 1000, default: 80}
      f_max: {description: "Upper end of the table and the histogram, in units of <P>.", type: number, exclusiveMinimum: 0, default: 5.0}
      seed: {description: "Seed of the sample, in [0, 2**63 - 1].", type: integer, minimum: 0, maximum: 9223372036854775807, default: 0}
  summary:
    description: Checks a scan's summary (results/<scan>/summary.md) makes beyond the per-curve fits.
    type: object
    additionalProperties: false
    default: {}
    properties:
      coulomb_limit:
        description: >-
          Compare <V'>(1 - T') with its exact T' -> 1 limit mu tau sigma^2 / 2
          (sigma^2 the variance of the force), in the summary and the figure
          coulomb_limit.
        type: boolean
        default: false
  limits:
    description: >
      The exact limits of the wall law: the local exponents d ln<V'>/d ln T'
      and d ln theta'/d ln<V'> between consecutive T' against the predicted
      small-T' powers (from the force density's small-force exponent), how
      far eq1 is from the exact T' -> 1 limit, and eq1 against laws exact at
      both ends with as many fitted constants.
    type: object
    additionalProperties: false
    default: {}
    properties:
      enabled:
        description: >-
          Write results/<run>/limits.{md,json,nc} and the figures
          local_exponents and limits_law. The paper's run enables it, so every
          scan does unless it says limits: {enabled: false}.
        type: boolean
        default: false
      window:
        description: "T' window [low, high] of the fits that are then extrapolated outside it."
        type: array
        minItems: 2
        maxItems: 2
        items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
        default: [0.2, 0.8]
      bootstrap:
        description: Bootstrap resamples of the replicas for the local exponents' intervals.
        type: integer
        minimum: 20
        default: 1000
      seed:
        description: Seed of the local exponents' bootstrap, in [0, 2**63 - 1].
        type: integer
        minimum: 0
        maximum: 9223372036854775807
        default: 0
  reconcile:
    description: >
      The reconciliation with the paper: every curve of the run (a force
      normalisation, an integrator, ...) fitted under every estimator, T'
      grid, T' window and fit convention is a reading of the paper's
      unstated method; the readings are ranked by how many of the paper's
      five constants round to its values at the best mu, then by the
      distance to them in rounding units.
    type: object
    additionalProperties: false
    default: {}
    properties:
      enabled:
        description: >-
          Write results/<run>/reconcile.{md,json,nc,csv} and the figure
          reconcile_constants (config/scans/reconcile.yaml enables it).
        type: boolean
        default: false
      estimators:
        description: Estimators of <V'> and theta' to cross (see fit.estimator).
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: string, enum: [time, nodes, sliding]}
        default: [time, nodes, sliding]
      windows:
        description: "T' windows [T_min, T_max] of the fits to cross; each must keep at least 4 T' of every T' grid."
        type: array
        minItems: 1
        items:
          type: array
          minItems: 2
          maxItems: 2
          items: {type: number, minimum: 0, exclusiveMaximum: 1}
        default: [[0.05, 0.95], [0.1, 0.9], [0.2, 0.8]]
      T_grids:
        description: >
          Named subsets of grid.T to cross (the whole grid is always one of
          them, named "all"). A name is letters, digits and _ . + - (it goes
          into file contents, tables and reports).
        type: object
        propertyNames: {pattern: "^[A-Za-z0-9_.+-]+$"}
        additionalProperties:
          description: "One T' grid: at least three T', each of them in grid.T."
          type: array
          minItems: 3
          items: {type: number, minimum: 0, exclusiveMaximum: 1}
        default: {}
      bootstrap:
        description: >
          Bootstrap resamples of the replicas per fit of a reported reading
          (the ranking itself is on point estimates; ties are judged on this
          bootstrap's spread).
        type: integer
        minimum: 20
        default: 400
      top:
        description: >
          Readings reported with bootstrap intervals, ties and all (more when
          the last of them is tied with the next ones).
        type: integer
        minimum: 1
        default: 10
      seed:
        description: Seed of the reconciliation's bootstrap, in [0, 2**63 - 1].
        type: integer
        minimum: 0
        maximum: 9223372036854775807
        default: 0
      mu_range:
        description: "The mu searched for each reading's best match, [low, high]: 2001 log-spaced values."
        type: array
        minItems: 2
        maxItems: 2
        items: {type: number, exclusiveMinimum: 0}
        default: [0.05, 5.0]
  compare:
    description: What the run's comparison with the paper (results/<run>/comparison.md) names.
    type: object
    additionalProperties: false
    default: {}
    properties:
      reconciliation:
        description: >
          Name of a scan in config/scans/ with reconcile.enabled: the
          comparison then names that scan's best reading and what stays
          unexplained, and the scan runs with this run. null: none. The
          paper's run names reconcile; neither a scan nor a --configfile
          inherits it.
        type: [string, "null"]
        pattern: "^[a-z0-9][a-z0-9_-]*$"
        default: null
  flows:
    description: >
      The wall law at work (results/<run>/flows.{nc,md} and the figures
      flows_*): steady flows under the mu(I) rheology of Jop, Forterre &
      Pouliquen (2006) - an inclined chute, plane shear and a vertical chute -
      each solved with no slip, Coulomb friction, the run's wall law and
      Navier slip with the slip length of the law's fixed-yield Navier fit.
      The bulk's mu(I) is fit.mu_s, fit.mu_2, fit.I0. SI units throughout. The
      paper's run enables it, and a --configfile merged onto it inherits
      it; a scan does not (config/scans/flows.yaml is the scan of it).
    type: object
    additionalProperties: false
    default: {}
    properties:
      enabled:
        description: Write the flow products.
        type: boolean
        default: false
      curve:
        description: >-
          The curve of the run whose wall law the flows use (a label of
          wall_law.nc, or a value only it has). null: the run's first curve
          (its only one, in a run of one curve); flows.md names it.
        type: [string, "null"]
        default: null
      wall_friction:
        description: >-
          Friction coefficients mu_w of the walls. The law at each is the run's
          rescaled by the exact scaling V' proportional to mu (no new
          simulation). null: the run's mu alone.
        type: [array, "null"]
        minItems: 1
        items: {type: number, exclusiveMinimum: 0}
        default: null
      profile_points:
        description: Points of each velocity profile across the flow.
        type: integer
        minimum: 2
        maximum: 1001
        default: 101
      grains:
        description: >-
          The grains, SI units. The wall law's reduced units become SI with
          m = rho_s pi d^3/6 and the mean normal force on a wall particle
          <P> = sigma_n A.
        type: object
        additionalProperties: false
        default: {}
        properties:
          diameter: {description: "Grain diameter d, m.", type: number, exclusiveMinimum: 0, default: 0.001}
          density: {description: "Density of the grains' material rho_s, kg/m^3.", type: number, exclusiveMinimum: 0, default: 2500.0}
          solid_fraction: {description: "Solid fraction phi: the bulk weighs phi rho_s g per volume.", type: number, exclusiveMinimum: 0, maximum: 1, default: 0.6}
          gravity: {description: "Acceleration of gravity g, m/s^2.", type: number, exclusiveMinimum: 0, default: 9.81}
          contact_area:
            description: "Wall area per wall particle A, m^2 (<P> = sigma_n A). null: d^2."
            type: [number, "null"]
            exclusiveMinimum: 0
            default: null
      chute:
        description: An inclined chute on a flat frictional base.
        type: object
        additionalProperties: false
        default: {}
        properties:
          angles:
            description: >-
              Inclinations theta, degrees, each in the flowing range
              (atan mu_s, atan mu_2): below it the layer is static, above it
              it accelerates.
            type: array
            minItems: 1
            items: {type: number}
            default: [22.0, 24.0, 26.0, 28.0, 30.0, 32.0]
          depths:
            description: Depths h of the layer, m.
            type: array
            minItems: 1
            items: {type: number, exclusiveMinimum: 0}
            default: [0.01, 0.02, 0.04]
      plane_shear:
        description: Plane shear between two flat walls at an imposed relative speed, no gravity.
        type: object
        additionalProperties: false
        default: {}
        properties:
          gap: {description: "Distance between the walls H, m.", type: number, exclusiveMinimum: 0, default: 0.02}
          normal_stress: {description: "Normal stress sigma, Pa.", type: number, exclusiveMinimum: 0, default: 1000.0}
          speeds:
            description: Relative speeds of the walls U, m/s.
            type: array
            minItems: 1
            items: {type: number, exclusiveMinimum: 0}
            default: [0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 1.0, 2.0]
      vertical_chute:
        description: >-
          Grains falling between two flat vertical walls. Closure: the normal
          stress is uniform across the gap and given; the weight phi rho_s g
          is carried by a shear stress linear across it.
        type: object
        additionalProperties: false
        default: {}
        properties:
          width: {description: "Distance between the walls W, m.", type: number, exclusiveMinimum: 0, default: 0.02}
          normal_stresses:
            description: >-
              Normal stresses sigma_w on the walls, Pa. The wall stress ratio is
              phi rho_s g W/(2 sigma_w): shear bands above mu_s, a static bulk
              below, no steady flow from mu_2 on.
            type: array
            minItems: 1
            items: {type: number, exclusiveMinimum: 0}
            default: [240.0, 260.0, 280.0, 300.0, 340.0, 380.0, 420.0, 500.0]
