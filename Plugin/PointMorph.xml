<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="PointMorph" class="vtkPointMorphFilter" label="Point Morph">
      <Documentation
        short_help="Physically based morph of one point-sampled surface into another."
        long_help="Morphs the Input surface (a point set, with or without triangles) into the Target with a meshless thin-shell model: the in-between shapes minimise stretching and bending energy.">
        Point Morph computes the in-between shapes of a morph from the Input (source, t = 0) to
        the Target (t = 1) by minimising the stretching and bending energy of a thin elastic shell
        whose rest strains are interpolated in t (after Bao, Guo and Qin, "Physically based
        morphing of point-sampled surfaces", 2005, with corrected mechanics). The morph parameter
        is exposed as time: the filter reports NumberOfFrames time steps in [0, 1] and any time in
        [0, 1] can be shown. Points correspond by index, or through a Target point array holding
        the Input index of each Target point. Method Linear gives the plain blend of positions
        for comparison.

        Point arrays: Normals (unit length; for a mesh the frame mesh's own vertex normals, as
        Generate Surface Normals gives them, so they are the Target's at t = 1; for a point cloud
        the morphed shell's normals, oriented like the Input's own normals), Displacement (position minus
        Input position), StretchingEnergy and BendingEnergy (energy per unit area of the
        deformation away from the Input: membrane and bending parts) and ResidualEnergy (energy
        per unit area of the strain left against the target strain interpolated to t),
        LogStretchingEnergy and LogBendingEnergy (log10 of the energy, floored at 1e-6 times the
        top of the path's range, so zeros sit at the bottom of the scale), SimulationNode (1 at
        the points chosen as simulation nodes, 0 elsewhere: where the model spent its nodes).
        Energies, normals and SimulationNode are given with Method Physical only.

        Field data (one value each; plot them against t with Plot Global Variables Over Time):
        MorphTime, the t of this frame (the requested time clamped to [0, 1]);
        TotalStretchingEnergy, TotalBendingEnergy and TotalResidualEnergy, the area-weighted sums
        of the point energies (the shell's energies of this frame);
        StretchingEnergyRange and BendingEnergyRange, two components: the smallest value and the
        99th percentile of the energy over all points of all cached continuation states, the same
        in every frame (a colour range for the whole morph, already known at t = 0 where every
        energy is 0; the percentile keeps a few hot spots from flattening the rest);
        LogStretchingEnergyRange and LogBendingEnergyRange, the same for the log arrays (six
        decades up to the log of the top). The four energy point arrays report these ranges as
        their data ranges (widened to a frame's own extremes), so a colour map set at t = 0 spans
        the morph. The line chart of Plot Global Variables Over Time shows the three totals by
        default; the other field arrays are in its series list, unticked;
        Solves, the number of linear solves spent on this frame: 0 when it is served from the
        cached continuation path (the default: every frame after the first), positive only when
        a frame is refined by Gauss-Newton iterations at t. The continuation itself runs once,
        at the first request after a change of the inputs or parameters;
        EndpointError, how far the path's end (the frame at t = 1) is from the Target: the largest
        point distance over the bounding-box diagonal, about 1e-15 when the morph lands. Above 1e-6
        the continuation stopped in another minimum of the shell energy (a Target that passes
        through itself, or a change too large for the steps), and the frame at t = 1 warns;
        with NumberOfNodes 0 (the automatic model) EstimatedError, the frame's estimated distance
        to the converged path over the diagonal, in the units of Tolerance.

        With Count Self Intersections on (both methods, meshes only): field data
        SelfIntersections, the number of intersecting pairs of triangles that share no point, and
        the cell array SelfIntersecting, the number of such pairs each cell takes part in.
      </Documentation>

      <InputProperty name="Input" command="SetInputConnection" port_index="0">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet"/>
        </DataTypeDomain>
        <InputArrayDomain name="input_point_arrays" attribute_type="point"
          number_of_components="1" optional="1"/>
        <Documentation
          short_help="The source surface (t = 0)."
          long_help="The source point set: a surface mesh or a point cloud (any vtkPointSet).">
          The source point set, shown at t = 0: a triangle mesh or a point cloud (vtkPolyData,
          vtkUnstructuredGrid or any other vtkPointSet). Its cells and point data are passed to
          the output.
        </Documentation>
      </InputProperty>

      <InputProperty name="Target" command="SetInputConnection" port_index="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet"/>
        </DataTypeDomain>
        <InputArrayDomain name="target_point_arrays" attribute_type="point"
          number_of_components="1" optional="1"/>
        <Documentation
          short_help="The target surface (t = 1)."
          long_help="The target point set, with the same number of points as the Input.">
          The target point set, reached at t = 1. It must have as many points as the Input; point
          i corresponds to Input point i unless a Correspondence Array is given.
        </Documentation>
      </InputProperty>

      <StringVectorProperty name="CorrespondenceArrayName" command="SetCorrespondenceArrayName"
        label="Correspondence Array Name" number_of_elements="1" default_values="(by index)">
        <ArrayListDomain name="array_list" input_domain_name="target_point_arrays"
          none_string="(by index)">
          <RequiredProperties>
            <Property name="Target" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation
          short_help="Optional Target point array giving the Input index of each Target point."
          long_help="A one-component Target point array: the Target point carrying id i corresponds to Input point i. (by index): point i corresponds to point i.">
          Optional one-component point array of the Target: the Target point carrying id i
          corresponds to Input point i. The ids must be a permutation of 0 .. n-1. Choose
          "(by index)" to match Target point i with Input point i. When the Input carries global
          point ids (the GlobalIds attribute that partitioned readers, D3 and Redistribute DataSet
          give), an id names the Input point with that global id instead of an index, so it keeps
          its meaning whatever order the Input's pieces were merged in; and with "(by index)", if
          both inputs carry GlobalIds, the points with equal global ids correspond.
        </Documentation>
      </StringVectorProperty>

      <IntVectorProperty name="Method" command="SetMethod" number_of_elements="1"
        default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Physical"/>
          <Entry value="1" text="Linear"/>
        </EnumerationDomain>
        <Documentation
          short_help="Physical (thin-shell energy) or Linear (blend of positions)."
          long_help="Physical: shapes minimising the shell's stretching and bending energy. Linear: (1 - t) Input + t Target.">
          Physical (default): each in-between shape minimises the stretching and bending energy of
          a thin shell. Linear: the blend (1 - t) Input + t Target of positions, the baseline that
          shrinks rotating parts; it has no energy arrays.
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="NumberOfFrames" command="SetNumberOfFrames" number_of_elements="1"
        default_values="101">
        <IntRangeDomain name="range" min="2" max="1001"/>
        <Documentation
          short_help="Number of time steps reported, evenly spanning [0, 1]."
          long_help="Number of time steps the filter reports for the animation, evenly spanning t in [0, 1].">
          Number of time steps the filter reports, evenly spanning t in [0, 1] (in [2, 1001];
          the default 101 puts t = 0.25, 0.5 and 0.75 on the time toolbar). Any
          time in [0, 1] can still be requested, for example with the animation in Sequence mode.
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="CountSelfIntersections" command="SetCountSelfIntersections"
        label="Count Self Intersections" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation
          short_help="Count the intersecting triangle pairs of each frame (meshes; both methods)."
          long_help="Adds field data SelfIntersections (the number of intersecting pairs of triangles that share no point) and the cell array SelfIntersecting (per cell, the number of such pairs it takes part in). Off by default: it costs some 30 frames.">
          Count, in every frame and for both methods, the pairs of triangles that intersect (cross,
          touch or overlap) without sharing a point: field data SelfIntersections (one integer;
          plot it with Plot Global Variables Over Time) and the cell array SelfIntersecting (per
          cell, the number of such pairs it takes part in: 0 where the surface is clear; Threshold
          it at 1 to see where the surface passes through itself). Polygons count as their fan
          triangles, strips as their triangles. Triangles sharing a point are never counted, so
          merge duplicate points (Clean) first. A point cloud has no triangles: nothing is counted
          and a warning says so. Off by default: on cat-05 (14410 triangles) a count takes about
          0.02 s of CPU, some 30 times a frame served from the cached path.
        </Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="YoungsModulus" command="SetYoungsModulus"
        label="Young's Modulus" number_of_elements="1" default_values="1.0">
        <DoubleRangeDomain name="range" min="1e-100" max="1e100"/>
        <Documentation
          short_help="Young's modulus E of the shell (positive)."
          long_help="Young's modulus E of the shell. It scales both stiffnesses, so with a uniform material it changes the energies, not the shapes.">
          Young's modulus E, in [1e-100, 1e100]. It scales the stretching and the bending stiffness
          alike, so with a uniform material it changes the energy values, not the shapes.
        </Documentation>
        <Hints>
          <!-- only the Physical method (0) uses it: hidden with Method Linear -->
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Method" value="0"/>
        </Hints>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="PoissonRatio" command="SetPoissonRatio" label="Poisson Ratio"
        number_of_elements="1" default_values="0.3">
        <DoubleRangeDomain name="range" min="-1" max="0.5"/>
        <Documentation
          short_help="Poisson ratio nu of the shell, in (-1, 0.5)."
          long_help="Poisson ratio nu of the shell, in (-1, 0.5), both ends excluded: how much the shell resists changes of area compared with shear.">
          Poisson ratio nu in (-1, 0.5), both ends excluded (the range of an isotropic material;
          negative values describe auxetic materials). With nu = 0 the energy is the Frobenius norm
          of the strain change, as in the paper.
        </Documentation>
        <Hints>
          <!-- only the Physical method (0) uses it: hidden with Method Linear -->
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Method" value="0"/>
        </Hints>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="Thickness" command="SetThickness" number_of_elements="1"
        default_values="0.0">
        <DoubleRangeDomain name="range" min="0" max="1e30"/>
        <Documentation
          short_help="Shell thickness h; 0 = 1% of the bounding-box diagonal."
          long_help="Shell thickness h in data units; 0 uses 1% of the Input's bounding-box diagonal. Thinner shells bend more easily than they stretch.">
          Shell thickness h in data units, in [0, 1e30]; 0 (default) uses 1% of the Input's
          bounding-box diagonal. The ratio of stretching to bending stiffness is 12 / h^2: thinner
          shells bend rather than stretch.
        </Documentation>
        <Hints>
          <!-- only the Physical method (0) uses it: hidden with Method Linear -->
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Method" value="0"/>
        </Hints>
      </DoubleVectorProperty>

      <StringVectorProperty name="YoungsModulusScaleArrayName" command="SetYoungsModulusScaleArrayName"
        label="Young's Modulus Scale Array Name" number_of_elements="1" default_values="(none)">
        <ArrayListDomain name="array_list" input_domain_name="input_point_arrays" none_string="(none)">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation
          short_help="Optional Input point array: a per-point factor on Young's modulus."
          long_help="A one-component Input point array of positive factors on Young's Modulus: stiff and soft regions of one surface. (none): uniform.">
          Optional one-component point array of the Input: per point, a positive factor on
          Young's Modulus, for stiff and soft regions of one surface (a stiff region keeps its
          shape longer). (none): a uniform material.
        </Documentation>
        <Hints>
          <!-- only the Physical method (0) uses it: hidden with Method Linear -->
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Method" value="0"/>
        </Hints>
      </StringVectorProperty>

      <StringVectorProperty name="ThicknessArrayName" command="SetThicknessArrayName"
        label="Thickness Array Name" number_of_elements="1" default_values="(none)">
        <ArrayListDomain name="array_list" input_domain_name="input_point_arrays" none_string="(none)">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation
          short_help="Optional Input point array: a per-point shell thickness (data units)."
          long_help="A one-component Input point array of positive thicknesses in data units, replacing Thickness. (none): uniform.">
          Optional one-component point array of the Input: per point, the shell thickness in data
          units (positive), replacing Thickness. Bending stiffness grows as the cube of the
          thickness, stretching stiffness linearly. (none): a uniform thickness.
        </Documentation>
        <Hints>
          <!-- only the Physical method (0) uses it: hidden with Method Linear -->
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Method" value="0"/>
        </Hints>
      </StringVectorProperty>

      <IntVectorProperty name="NumberOfNodes" command="SetNumberOfNodes" number_of_elements="1"
        default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0"/>
        <Documentation
          short_help="0 (default): the automatic model, for Tolerance; above 0: a fixed number of simulation nodes."
          long_help="0 (default): the automatic model, whose nodes and steps are chosen for Tolerance; above 0: the fixed model, that many simulation nodes chosen by hierarchical clustering (2048 was the default of earlier versions), solved in IncrementalSteps steps.">
          0 (the default) chooses the automatic model: the plan picks the node count and the
          continuation steps so that every frame is within Tolerance of the converged path, with as
          few nodes as the scene needs (a smooth or partial deformation: 256-512 nodes). An
          articulated pose, where parts turn against each other while the surface stretches at the
          joints and no path converges to a tolerance on positions, gets 2048 nodes with at most 16
          neighbours and steps of 3 iterations (at least 2, one per 0.75 rad of turn, one more where a
          state does not settle), without EstimatedError: as faithful as the fixed 2048 nodes and
          about 2x faster (Benchmarks/REPORT.md). Where no step converges on a surface that strains
          everywhere alike (a flat sheet bent into a cap) it takes the fixed model of 2048 nodes.
          Above 0: the fixed model, that many simulation nodes chosen by hierarchical clustering of
          the Input (every point when it has fewer), solved in IncrementalSteps steps; fewer are
          faster, every point is still evaluated from the nodes; at least NeighborhoodSize + 1. With
          several MPI processes only the fixed model spreads the plan over them
          (docs/Distributed.md): give NumberOfNodes 2048 there.
        </Documentation>
        <Hints>
          <!-- only the Physical method (0) uses it: hidden with Method Linear -->
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Method" value="0"/>
        </Hints>
      </IntVectorProperty>

      <IntVectorProperty name="NeighborhoodSize" command="SetNeighborhoodSize"
        number_of_elements="1" default_values="24" panel_visibility="advanced">
        <IntRangeDomain name="range" min="3" max="256"/>
        <Documentation
          short_help="Nearest nodes per point for the meshless approximation (20-30)."
          long_help="Number K of nearest nodes in each point's neighbourhood for the moving least squares approximation; 20 to 30 is typical, at least 6.">
          Number K of nearest nodes in each point's moving least squares neighbourhood (default
          24, in [3, 256]). Smaller is faster but noisier; the quadratic basis needs at least 6,
          the linear one 3, and the Input at least K + 1 points. Where the nodes are nearly all the
          points, K is raised so that a neighbourhood spans at least 40 points.
        </Documentation>
        <Hints>
          <!-- only the Physical method (0) uses it: hidden with Method Linear -->
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Method" value="0"/>
        </Hints>
      </IntVectorProperty>

      <DoubleVectorProperty name="Tolerance" command="SetTolerance" number_of_elements="1"
        default_values="0.001">
        <DoubleRangeDomain name="range" min="0" max="0.1"/>
        <!-- No unmatched square bracket in the help text ("(0, 0.1]"): ParaView 5.11 splits the
             generated help page as a CMake list, which such a bracket stops, and the next filter's page
             is lost. -->
        <Documentation
          short_help="The automatic model's tolerance: distance of every frame to the converged path, over the diagonal."
          long_help="With NumberOfNodes = 0: the wanted distance of every frame to the converged path, relative to the Input's bounding-box diagonal (default 1e-3).">
          With NumberOfNodes = 0 (the automatic model): the wanted distance of every frame to the
          converged path, relative to the Input's bounding-box diagonal (default 1e-3; above 0, at most 0.1).
          The plan chooses the continuation steps and the number of nodes to meet it; the field data
          EstimatedError of each frame is its estimate, in the same units. An articulated pose gets
          the articulated model whatever the tolerance, and no EstimatedError (see NumberOfNodes).
          Unused with NumberOfNodes greater than 0.
        </Documentation>
        <Hints>
          <!-- only the automatic model (NumberOfNodes = 0) uses it -->
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="NumberOfNodes" value="0"/>
        </Hints>
      </DoubleVectorProperty>

      <IntVectorProperty name="DetectArticulation" command="SetDetectArticulation" number_of_elements="1"
        default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation
          short_help="The automatic model: give an articulated pose the articulated model at once."
          long_help="With NumberOfNodes = 0: measure the scene first and give an articulated pose (parts turning against each other while the surface stretches at the joints) the articulated model, without EstimatedError. Off: always solve for Tolerance first.">
          With NumberOfNodes = 0: measure the scene first, and give an articulated pose (parts that
          turn against each other while the surface stretches at the joints) the articulated model
          at once: 2048 nodes, at most 16 neighbours, 2 or more steps, no EstimatedError (about 2x
          faster than the default on the horse and cat poses). Off: always solve the node loop for
          Tolerance first, and take the articulated model only where its steps stall (the first
          step of the articulated model already sends a scene that is not a pose after all, such as
          a bend whose metric changes only in part, to that loop).
        </Documentation>
        <Hints>
          <!-- only the automatic model (NumberOfNodes = 0) uses it -->
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="NumberOfNodes" value="0"/>
        </Hints>
      </IntVectorProperty>

      <IntVectorProperty name="IncrementalSteps" command="SetIncrementalSteps"
        number_of_elements="1" default_values="5" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="1000"/>
        <Documentation
          short_help="Continuation steps between t = 0 and t = 1."
          long_help="Number N of continuation steps from t = 0 to t = 1; each step is solved and cached with its path tangent, other times are interpolated from the two cached steps around them.">
          Number N of continuation steps t_k = k / N (default 5, the knee of the speed-against-error
          curve; in [1, 1000]). Each step is solved once and cached with the tangent of the path; a time between
          steps is a cubic Hermite interpolation of the cached path (no solve). More steps follow
          large rotations more reliably.
        </Documentation>
        <Hints>
          <!-- only the Physical method (0) uses it: hidden with Method Linear -->
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Method" value="0"/>
        </Hints>
      </IntVectorProperty>

      <IntVectorProperty name="IterationsPerStep" command="SetIterationsPerStep"
        number_of_elements="1" default_values="2" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="50"/>
        <Documentation
          short_help="Gauss-Newton iterations per continuation step."
          long_help="Number of Gauss-Newton iterations per continuation step (default 2).">
          Gauss-Newton iterations per continuation step (default 2, in [1, 50]). One is faster and
          less accurate; more than three rarely helps.
        </Documentation>
        <Hints>
          <!-- only the Physical method (0) uses it: hidden with Method Linear -->
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Method" value="0"/>
        </Hints>
      </IntVectorProperty>

      <DoubleVectorProperty name="FrameCacheBudget" command="SetFrameCacheBudget"
        label="Frame Cache Budget" number_of_elements="1" default_values="256"
        panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1e6"/>
        <Documentation
          short_help="Memory (MiB) the frame cache may take; 0 never keeps it."
          long_help="The frame cache keeps, for every cached continuation state, each point's approximant and derivatives, so a new frame costs about half. It is kept only up to this many MiB (about 1.7 kB per point at 5 steps); above, frames are computed from the nodes.">
          The frame cache keeps, for every cached continuation state, each point's approximant and
          its derivatives, so that a new frame costs about half as much (measured 1.7-1.9x on the
          benchmark's bar, torus and sphere). It takes about 1.7 kB per point at 5 steps and is kept
          only up to this many MiB (default 256, some 150 000 points; in [0, 1e6]); above it, frames are computed
          from the simulation nodes, the same frames to rounding. 0 never keeps it.
        </Documentation>
        <Hints>
          <!-- only the Physical method (0) uses it: hidden with Method Linear -->
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Method" value="0"/>
        </Hints>
      </DoubleVectorProperty>

      <IntVectorProperty name="ComputeEnergies" command="SetComputeEnergies"
        number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation
          short_help="Compute the energy density arrays and their totals."
          long_help="Compute StretchingEnergy, BendingEnergy and ResidualEnergy point arrays and their totals in field data.">
          Compute the point arrays StretchingEnergy, BendingEnergy and ResidualEnergy (energy per
          unit area, measured from the Input) and their totals in field data. Off saves time when
          only the shapes are needed.
        </Documentation>
        <Hints>
          <!-- only the Physical method (0) uses it: hidden with Method Linear -->
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Method" value="0"/>
        </Hints>
      </IntVectorProperty>

      <IntVectorProperty name="DetailOffsets" command="SetDetailOffsets" number_of_elements="1"
        default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation
          short_help="Carry fine detail as offsets in each point's local frame."
          long_help="Carry each point's offset from the node approximation in its local frame, so detail finer than the node spacing follows the surface.">
          Carry each point's offset from the smooth node approximation in its local frame, so
          detail finer than the node spacing (or noise) follows the surface instead of being
          smoothed away.
        </Documentation>
        <Hints>
          <!-- only the Physical method (0) uses it: hidden with Method Linear -->
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Method" value="0"/>
        </Hints>
      </IntVectorProperty>

      <IntVectorProperty name="FineLevel" command="SetFineLevel" number_of_elements="1"
        default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation
          short_help="Refine every in-between frame at the scale of the point spacing."
          long_help="Refine every in-between frame at the scale of the point spacing: each short edge between neighbouring points takes its interpolated vector, turned half by the shell's local rotation and half as rigidly as possible.">
          Refine every in-between frame at the scale of the point spacing: each short edge between
          points that are neighbours in both inputs takes the vector interpolated between them, turned
          half by the shell's local rotation and half as rigidly as possible (the point's own turn from
          source to target, taken the way the shell turns), and where the Input has polygons each
          triangle adds its own turn and stretch, so that folds bend as the inputs' dihedral angles
          interpolate; one sparse solve at most every 0.2 in time (0.1 without an EstimatedError: the articulated and the fixed model),
          on a factor computed once per path, the corrections interpolated between. Bends and areas
          then follow the inputs at the mesh's own scale; a heterogeneous material (Young's Modulus
          Scale Array Name, Thickness Array Name) weighs the edges as it weighs the shell. The ends stay exact. Off: the
          shell's points as they are.
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Method" value="0"/>
        </Hints>
      </IntVectorProperty>

      <IntVectorProperty name="Basis" command="SetBasis" number_of_elements="1"
        default_values="0" panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Quadratic"/>
          <Entry value="1" text="Linear (paper)"/>
        </EnumerationDomain>
        <Documentation
          short_help="Polynomial basis of the meshless approximation."
          long_help="Quadratic (default) carries bending; Linear is the paper's basis, which cannot represent curvature and is kept for comparison only.">
          Quadratic (default): (1, x, y, x^2, xy, y^2), which carries bending. Linear (paper):
          (1, x, y), whose second derivatives vanish, so bending is not represented; kept to
          compare with the paper.
        </Documentation>
        <Hints>
          <!-- only the Physical method (0) uses it: hidden with Method Linear -->
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Method" value="0"/>
        </Hints>
      </IntVectorProperty>

      <DoubleVectorProperty name="TimestepValues" information_only="1" repeatable="1">
        <TimeStepsInformationHelper/>
        <Documentation
          short_help="The time steps the filter reports (t in [0, 1])."
          long_help="The NumberOfFrames time steps the filter reports, evenly spanning [0, 1].">
          The time steps the filter reports: NumberOfFrames values evenly spanning [0, 1].
        </Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="TimeRange" information_only="1">
        <TimeRangeInformationHelper/>
        <Documentation
          short_help="The time range of the morph, [0, 1]."
          long_help="The time range the filter reports: [0, 1].">
          The time range the filter reports: [0, 1].
        </Documentation>
      </DoubleVectorProperty>

      <PropertyGroup label="Morph">
        <Property name="CorrespondenceArrayName"/>
        <Property name="Method"/>
        <Property name="NumberOfFrames"/>
        <Property name="CountSelfIntersections"/>
      </PropertyGroup>
      <PropertyGroup label="Material">
        <Property name="YoungsModulus"/>
        <Property name="PoissonRatio"/>
        <Property name="Thickness"/>
        <Property name="YoungsModulusScaleArrayName"/>
        <Property name="ThicknessArrayName"/>
      </PropertyGroup>
      <PropertyGroup label="Discretisation">
        <Property name="NumberOfNodes"/>
        <Property name="Tolerance"/>
        <Property name="DetectArticulation"/>
        <Property name="NeighborhoodSize"/>
        <Property name="Basis"/>
        <Property name="DetailOffsets"/>
        <Property name="FineLevel"/>
      </PropertyGroup>
      <PropertyGroup label="Solver">
        <Property name="IncrementalSteps"/>
        <Property name="IterationsPerStep"/>
        <Property name="ComputeEnergies"/>
        <Property name="FrameCacheBudget"/>
      </PropertyGroup>

      <Hints>
        <ShowInMenu category="PointMorph"/>
        <Visibility replace_input="1"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
