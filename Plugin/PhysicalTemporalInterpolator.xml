<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="PhysicalTemporalInterpolator" class="vtkPhysicalTemporalInterpolator"
      label="Physical Temporal Interpolator">
      <Documentation
        short_help="Physically based in-betweens of a keyframe series (a temporal point set)."
        long_help="Fills the gaps of a temporal point set (keyframes: the same points in the same order at every time step) with Point Morph's thin-shell path from keyframe to keyframe, continuous in velocity at the keyframes.">
        Physical Temporal Interpolator plays a temporal point set (a file series, a .pvd, a
        simulation's saved steps, an animator's key poses: the same points in the same order at
        every time step, times not necessarily uniform) through Point Morph's physically based path
        between consecutive keyframes, instead of the straight lines of Temporal Interpolator.
        Each segment is one Point Morph from keyframe k to keyframe k + 1, solved once and cached;
        its time is warped so that the motion does not jump at the keyframes (exactly continuous
        where the motions on both sides of a keyframe go the same way; where the motion reverses,
        the series comes to rest at the keyframe). At each input time the output is that keyframe
        exactly. Output time steps as Temporal Interpolator's: DiscreteTimeStepInterval, else
        ResampleFactor steps per keyframe interval, else (both 0) the time range only.

        Output: Point Morph's arrays (Normals, Displacement, the energies relative to the segment's
        first keyframe) and field data, plus SeriesTime (the time shown), Keyframe (the segment's
        first keyframe) and MorphTime (the segment's own parameter after the warp).
      </Documentation>

      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet"/>
        </DataTypeDomain>
        <Documentation
          short_help="The keyframes: a temporal point set with two or more time steps."
          long_help="A temporal point set with two or more time steps, the same points in the same order at every step.">
          The keyframes: a temporal point set with two or more time steps, the same points in the
          same order at every step.
        </Documentation>
      </InputProperty>

      <DoubleVectorProperty name="DiscreteTimeStepInterval" command="SetDiscreteTimeStepInterval"
        number_of_elements="1" default_values="0.0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation
          short_help="Output time steps at this interval from the first keyframe time; 0: see Resample Factor."
          long_help="If positive, the output has time steps at this interval from the first keyframe's time; 0 uses Resample Factor.">
          If positive, the output has time steps at this interval from the first keyframe's time
          (as Temporal Interpolator's); 0 uses Resample Factor.
        </Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty name="ResampleFactor" command="SetResampleFactor" number_of_elements="1"
        default_values="0">
        <IntRangeDomain name="range" min="0" max="1000"/>
        <Documentation
          short_help="Output time steps per keyframe interval; 0: the time range only (any time)."
          long_help="With Discrete Time Step Interval 0: this many output time steps per keyframe interval; 0 reports the time range only, so that any time can be shown.">
          With Discrete Time Step Interval 0: this many output time steps per keyframe interval;
          0 reports the time range only, so that any time can be shown.
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="NumberOfNodes" command="SetNumberOfNodes" number_of_elements="1"
        default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0"/>
        <Documentation short_help="Point Morph's Number Of Nodes, for every segment (0, the default: the automatic model)."
          long_help="Point Morph's Number Of Nodes (0, the default: the automatic model; above 0 the fixed model), for every segment.">
          Point Morph's Number Of Nodes (0, the default: the automatic model; above 0 the fixed
          model), for every segment.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Tolerance" command="SetTolerance" number_of_elements="1"
        default_values="0.001" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="0.1"/>
        <Documentation short_help="Point Morph's Tolerance (the automatic model), for every segment."
          long_help="Point Morph's Tolerance, used by the automatic model (Number Of Nodes 0), for every segment.">
          Point Morph's Tolerance, used by the automatic model (Number Of Nodes 0), for every segment.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="NeighborhoodSize" command="SetNeighborhoodSize" number_of_elements="1"
        default_values="24" panel_visibility="advanced">
        <IntRangeDomain name="range" min="3" max="256"/>
        <Documentation short_help="Point Morph's Neighborhood Size, for every segment."
          long_help="Point Morph's Neighborhood Size, for every segment.">
          Point Morph's Neighborhood Size, for every segment.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="YoungsModulus" command="SetYoungsModulus" label="Young's Modulus"
        number_of_elements="1" default_values="1.0">
        <DoubleRangeDomain name="range" min="1e-100" max="1e100"/>
        <Documentation short_help="Point Morph's Young's Modulus, for every segment."
          long_help="Point Morph's Young's Modulus, for every segment.">
          Point Morph's Young's Modulus, for every segment.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="PoissonRatio" command="SetPoissonRatio" label="Poisson Ratio"
        number_of_elements="1" default_values="0.3">
        <DoubleRangeDomain name="range" min="-1" max="0.5"/>
        <Documentation short_help="Point Morph's Poisson Ratio, for every segment."
          long_help="Point Morph's Poisson Ratio, for every segment.">
          Point Morph's Poisson Ratio, for every segment.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Thickness" command="SetThickness" number_of_elements="1"
        default_values="0.0">
        <DoubleRangeDomain name="range" min="0" max="1e30"/>
        <Documentation short_help="Point Morph's Thickness (0: 1% of each segment's diagonal)."
          long_help="Point Morph's Thickness (0: 1% of the bounding-box diagonal of the segment's first keyframe), for every segment.">
          Point Morph's Thickness (0: 1% of the bounding-box diagonal of the segment's first
          keyframe), for every segment.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="IncrementalSteps" command="SetIncrementalSteps" number_of_elements="1"
        default_values="5" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="1000"/>
        <Documentation short_help="Point Morph's Incremental Steps, for every segment."
          long_help="Point Morph's Incremental Steps, for every segment.">
          Point Morph's Incremental Steps, for every segment.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="IterationsPerStep" command="SetIterationsPerStep" number_of_elements="1"
        default_values="2" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="50"/>
        <Documentation short_help="Point Morph's Iterations Per Step, for every segment."
          long_help="Point Morph's Iterations Per Step, for every segment.">
          Point Morph's Iterations Per Step, for every segment.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="FineLevel" command="SetFineLevel" number_of_elements="1"
        default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation short_help="Point Morph's Fine Level, for every segment."
          long_help="Point Morph's Fine Level, for every segment.">
          Point Morph's Fine Level, for every segment.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeEnergies" command="SetComputeEnergies" number_of_elements="1"
        default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation short_help="Point Morph's Compute Energies, for every segment."
          long_help="Point Morph's Compute Energies (energies relative to the segment's first keyframe), for every segment.">
          Point Morph's Compute Energies (energies relative to the segment's first keyframe), for
          every segment.
        </Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="TimestepValues" information_only="1" repeatable="1">
        <TimeStepsInformationHelper/>
        <Documentation short_help="The output's time steps."
          long_help="The output's time steps (none when both Discrete Time Step Interval and Resample Factor are 0).">
          The output's time steps (none when both Discrete Time Step Interval and Resample Factor are 0).
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="TimeRange" information_only="1">
        <TimeRangeInformationHelper/>
        <Documentation short_help="The keyframes' time range."
          long_help="The output's time range: the first and the last keyframe's times.">
          The output's time range: the first and the last keyframe's times.
        </Documentation>
      </DoubleVectorProperty>

      <PropertyGroup label="Time">
        <Property name="DiscreteTimeStepInterval"/>
        <Property name="ResampleFactor"/>
      </PropertyGroup>
      <PropertyGroup label="Material">
        <Property name="YoungsModulus"/>
        <Property name="PoissonRatio"/>
        <Property name="Thickness"/>
      </PropertyGroup>
      <PropertyGroup label="Model">
        <Property name="NumberOfNodes"/>
        <Property name="Tolerance"/>
        <Property name="NeighborhoodSize"/>
        <Property name="FineLevel"/>
        <Property name="IncrementalSteps"/>
        <Property name="IterationsPerStep"/>
        <Property name="ComputeEnergies"/>
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="Temporal"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
