$schema: "https://json-schema.org/draft/2020-12/schema"
title: stickslip run (the paper's setup or a scan)
description: >
  One run of the pipeline. config/config.yaml is the paper's run; every file
  under config/scans/ is a scan with the same schema. config/README.md
  documents each key.
type: object
additionalProperties: false
properties:
  max_cpu_hours:
    description: >
      Refuse a call whose points still to simulate would take more than this
      many CPU-hours (estimated at the measured rates, printed at the start of
      every call). Read from the call's config (config/config.yaml, a
      --configfile, or --config max_cpu_hours=N); raise it to confirm a large run.
    type: number
    exclusiveMinimum: 0
    default: 48
  batch_seconds:
    description: >
      Estimated seconds of simulation each simulate job (a batch of points)
      carries at least, while there is enough work for every core (or
      cluster job) to have one (stickslip.planning.batches). Unset: 20 on a
      local executor, 600 on a cluster. Read from the call's config (a
      --configfile, or --config batch_seconds=N).
    type: number
    exclusiveMinimum: 0
  scan:
    description: >
      Run config/scans/<scan>.yaml instead of this file ("all": every shipped
      scan). Given on the command line: snakemake --config scan=NAME.
    type: string
  name:
    description: Name of the run; its products go to results/<name>/.
    type: string
    pattern: "^[a-z0-9][a-z0-9_-]*$"
    default: paper
  description:
    description: One line on what the run is for (shown in its summary).
    type: string
    default: ""
  stream:
    description: >
      Force stream version: which exact sampler turns the replicas' random
      numbers into force nodes (stickslip.forces.STREAMS). 1, the default
      when the key is absent: the family's own samplers, as every result
      before version 2. 2: the table-driven sampler (stickslip.table_sampler),
      faster (README.md, "Benchmark"). Part of every
      point's name (_stream2 after the seed; nothing for 1) and of its seed
      derivation, so points of the two versions are never mixed. No default
      is filled in, so that a run without the key keeps its config as it was.
    type: integer
    enum: [1, 2]
  grid:
    description: Values along each axis; every combination is a simulated point.
    type: object
    additionalProperties: false
    default: {}
    properties:
      T:
        description: >-
          mean rescaled tangential forces T' = T/(mu <P>), each in [0, 1):
          at T' >= 1 the particle accelerates without bound (no steady state)
        type: array
        minItems: 1
        items: {type: number, minimum: 0, exclusiveMaximum: 1}
        default: [0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95]
      mu:
        description: >-
          particle-wall friction coefficients, each in [1e-6, 1e6] (beyond,
          the time integrals of V'^2 overflow, and below they underflow;
          stickslip.simulation.MIN_MU and MAX_MU)
        type: array
        minItems: 1
        items: {type: number, minimum: 1.0e-6, maximum: 1000000}
        default: [0.6438]
      distribution:
        description: >
          Force distributions by label; each is a spec {family, parameters...,
          truncate: [f_min, f_max], normalisation} checked by
          stickslip.forces.make_distribution, which knows the families
          (stickslip.families.FAMILIES; `stickslip distributions` lists them)
          and their parameters, and names the key of a bad one.
        type: object
        minProperties: 1
        propertyNames:
          description: >-
            a label names the distribution's files: letters, digits and _ . + -
            (stickslip.grid.LABEL_PATTERN, the Snakefile's label wildcard)
          pattern: "^[A-Za-z0-9_.+-]+$"
        additionalProperties:
          type: object
          required: [family]
          properties:
            family:
              description: a family of stickslip.families.FAMILIES (the registry is the only list)
              type: string
            truncate:
              type: array
              minItems: 2
              maxItems: 2
              items: {type: [number, "null"]}
            normalisation:
              description: >
                unit-mean (rescale the nodes to unit mean) or as-written (the
                density as written, P' relative to 1: the paper's "P_ave" read
                as the unit of f rather than the mean)
              type: string
              enum: [unit-mean, as-written]
        default:
          mueth: {family: mueth, a: 3.0, b: 0.75, beta: 1.5}
      fluctuating:
        description: Which force fluctuates, P (normal, the paper) or T (tangential).
        type: array
        minItems: 1
        items: {type: string, enum: [P, T]}
        default: [P]
      integrator:
        description: >-
          how the equation of motion is integrated: exact (event-driven, the
          default) or euler-<dt>, forward Euler with step dt in t' (a reading
          of the paper's unstated method)
        type: array
        minItems: 1
        items: {type: string, pattern: "^(exact|euler-[0-9.e+-]+)$"}
        default: [exact]
      tau:
        description: >-
          rearrangement times between force nodes, in units of the relaxation
          time, each in [1e-6, 1e6] (beyond, the time integrals of V'^2
          overflow, and below they underflow; stickslip.simulation.MIN_TAU
          and MAX_TAU)
        type: array
        minItems: 1
        items: {type: number, minimum: 1.0e-6, maximum: 1000000}
        default: [1.0]
      intervals:
        description: Rearrangement intervals averaged over per replica (after the burn-in).
        type: array
        minItems: 1
        items: {type: integer, minimum: 1}
        default: [4000000]
      burn_in:
        description: Leading intervals discarded per replica (the run starts at rest).
        type: array
        minItems: 1
        items: {type: integer, minimum: 0}
        default: [1000]
      replicas:
        description: >-
          independent replicas per point, at least 2 (standard errors come from
          their spread; stickslip.statistics.MIN_REPLICAS, as `stickslip simulate --replicas`)
        type: array
        minItems: 1
        items: {type: integer, minimum: 2}
        default: [16]
      seed:
        description: >-
          base seeds, each in [0, 2**63 - 1] (stored as 64-bit NetCDF
          attributes); replica streams derive from (seed, distribution, replica)
        type: array
        minItems: 1
        items: {type: integer, minimum: 0, maximum: 9223372036854775807}
        default: [20080101]
  simulate:
    description: How the simulate jobs run (not what they compute; no point depends on it).
    type: object
    additionalProperties: false
    default: {}
    properties:
      threads:
        description: >-
          threads of each simulate job, its replicas running in parallel
          (bit-identical to one thread); the rule takes the largest over the
          runs of an invocation, Snakemake caps it at --cores, and on SLURM it
          is the job's --cpus-per-task
        type: integer
        minimum: 1
        default: 1
  fit:
    type: object
    additionalProperties: false
    default: {}
    properties:
      T_min:
        description: Smallest T' used by the fits.
        type: number
        minimum: 0
        exclusiveMaximum: 1
        default: 0.0
      T_max:
        description: Largest T' used by the fits.
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
        default: 0.999
      bootstrap:
        description: Bootstrap resamples of the replicas for the 95 % intervals.
        type: integer
        minimum: 20
        default: 1000
      seed:
        description: Seed of the bootstrap, in [0, 2**63 - 1].
        type: integer
        minimum: 0
        maximum: 9223372036854775807
        default: 0
      estimator:
        description: >-
          estimator of <V'> and theta': time (time averages), nodes (V'
          sampled at the force nodes) or sliding (averages over the time
          spent sliding)
        type: string
        enum: [time, nodes, sliding]
        default: time
      mu_s:
        description: >
          mu_s of mu(I); T'_Y = mu_s/mu in the fixed-yield Navier fit and in
          figure 4. null: Jop et al. glass beads, tan 20.9 deg.
        type: [number, "null"]
        exclusiveMinimum: 0
        default: null
      mu_2:
        description: "mu_2 of mu(I), for figure 4. null: Jop et al. glass beads, tan 32.76 deg."
        type: [number, "null"]
        exclusiveMinimum: 0
        default: null
  trace:
    description: The short trajectory of figure 2, for the first value of every other axis.
    type: object
    additionalProperties: false
    default: {}
    properties:
      T:
        type: number
        minimum: 0
        exclusiveMaximum: 1
        default: 0.5
      intervals: {type: integer, minimum: 1, maximum: 1000, default: 12}
      burn_in: {type: integer, minimum: 0, default: 1000}
      replica: {type: integer, minimum: 0, maximum: 9223372036854775807, default: 0}
      samples_per_interval: {type: integer, minimum: 2, maximum: 10000, default: 400}
  forces:
    description: The tabulated distributions and their sample histograms.
    type: object
    additionalProperties: false
    default: {}
    properties:
      sample_size: {type: integer, minimum: 1000, default: 1000000}
      bins: {type: integer, minimum: 10, maximum: 1000, default: 80}
      f_max: {description: "Upper end of the tabulation, in units of <P>.", type: number, exclusiveMinimum: 0, default: 5.0}
      seed: {description: "Seed of the sample, in [0, 2**63 - 1].", type: integer, minimum: 0, maximum: 9223372036854775807, default: 0}
  summary:
    description: Scan checks beyond the per-curve fits.
    type: object
    additionalProperties: false
    default: {}
    properties:
      coulomb_limit:
        description: Compare <V'>(1 - T') with its T' -> 1 limit mu tau sigma^2 / 2.
        type: boolean
        default: false
  limits:
    description: >
      The exact limits of the wall law (stickslip.limits): local exponents of
      <V'>(T') and theta'(<V'>) against the small-force powers, eq1 at T' -> 1,
      and eq1 against a law that honours both limits.
    type: object
    additionalProperties: false
    default: {}
    properties:
      enabled:
        description: Write results/<run>/limits.{md,json,nc} and the figures local_exponents, limits_law.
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
        description: Bootstrap resamples of the replicas for the local exponents.
        type: integer
        minimum: 20
        default: 1000
      seed:
        description: Seed of that bootstrap, in [0, 2**63 - 1].
        type: integer
        minimum: 0
        maximum: 9223372036854775807
        default: 0
  reconcile:
    description: >
      The readings of the paper's unstated method crossed with the fit
      conventions (stickslip.reconcile): every curve of the run (force
      normalisation, integrator, ...) under every estimator, T' window and
      T' grid, ranked by how many of the paper's five constants round to
      its values at the best mu.
    type: object
    additionalProperties: false
    default: {}
    properties:
      enabled:
        description: Write results/<run>/reconcile.{md,json,nc,csv} and the figure reconcile_constants.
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
        description: "T' windows [T_min, T_max] of the fits to cross."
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
          them, named "all"); each value must be in grid.T. A name is letters,
          digits and _ . + - (it goes into file contents, tables and reports).
        type: object
        propertyNames: {pattern: "^[A-Za-z0-9_.+-]+$"}
        additionalProperties:
          type: array
          minItems: 3
          items: {type: number, minimum: 0, exclusiveMaximum: 1}
        default: {}
      bootstrap:
        description: >
          Bootstrap resamples of the replicas per fit of a reported reading
          (the ranking itself is on point estimates).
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
        description: Seed of the bootstrap, in [0, 2**63 - 1].
        type: integer
        minimum: 0
        maximum: 9223372036854775807
        default: 0
      mu_range:
        description: "The mu searched for the best match, [low, high], log-spaced."
        type: array
        minItems: 2
        maxItems: 2
        items: {type: number, exclusiveMinimum: 0}
        default: [0.05, 5.0]
  compare:
    description: The comparison with the paper.
    type: object
    additionalProperties: false
    default: {}
    properties:
      reconciliation:
        description: >
          Name of the run (a scan in config/scans/ with reconcile.enabled)
          whose best reading the comparison names; null: none.
        type: [string, "null"]
        pattern: "^[a-z0-9][a-z0-9_-]*$"
        default: null
