<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="PointCorrespondence" class="vtkPointCorrespondenceFilter" label="Point Correspondence">
      <Documentation
        short_help="Registers the Input surface onto a Target sampled differently, for Point Morph."
        long_help="Moves every Input point onto the Target surface (any point count and order) by a rigid start and a thin-shell regularised non-rigid registration, so that the output corresponds to the Input by index.">
        Point Correspondence registers the Input surface onto the Target, which may have any number
        of points in any order (two scans, or two meshes made apart). The output has the Input's
        points and cells, point i being where Input point i lands on the Target surface, so that
        Point Morph can take it as its Target: PointMorph(Input=src,
        Target=PointCorrespondence(Input=src, Target=tgt)).

        Method: a rigid start that survives any rotation of the Target (candidate orientations
        from the principal axes, a scale from the second moments, each refined by rigid
        point-to-plane ICP, the lowest symmetric residual kept), then a non-rigid registration
        regularised by the same thin-shell energy the morph uses, with the placed Input as rest
        shape, the stiffness annealed from stiff to soft (Amberg et al. 2007, optimal step
        non-rigid ICP), solved by Gauss-Newton with CHOLMOD on the simulation nodes; each point
        is finally projected onto the Target's tangent plane. Unless PosesOfOneShape is on, a
        last pass whose rest shape follows the map, pulled by the Target points left far from
        the output, brings it into horns, ears and legs the first pass did not reach; its map is
        kept where it lowers the far tail (TargetToOutput99) by a fifth or more.

        Point arrays: TargetDistance (distance of each output point to the Target surface),
        NearestTargetId (the Target point nearest it), MapStretch (how much the map stretches
        the surface around each point: the mean absolute log change of the lengths to its 8
        nearest Input points, the map's overall scale taken out). Field data: MeanResidual (mean
        TargetDistance over the Target's bounding-box diagonal), TargetCoverage (fraction of
        Target points within CoverageRadius of the output), MeanTargetToOutput (mean distance
        of the Target points to the output, over the diagonal), TargetToOutput99 and
        TargetToOutputMax (the 99th percentile and the largest of that distance: a missing horn
        or tail shows here), MapStretchMedian, Implausibility (above 1 the map is implausible;
        judged on the map before the reach pass, which would hide a misplaced part),
        GlobalCandidate (which of the placements tried, each carried through the
        registration, gave the map that folds and stretches the surface least: 0 the intrinsic
        placement, 1 to 3 the best principal-axis placements), IntrinsicAgreement (the share of
        samples whose wave kernel signature match agrees with the intrinsic placement),
        ReachPass (1 where that last pass's map was kept), TargetToOutput99BeforeReach,
        RigidTransform (the rigid start as a 4 x 4 matrix, row major: scale, rotation,
        translation, to reuse or undo) and FoldedPoints (output points whose normal faced
        against the Target's after the non-rigid stage, a fold, and that were smoothed back onto
        it). Warnings, each naming LandmarkPairs as the fix: a coverage below 95%; a far tail
        above 1.8% of the diagonal (a part of the Target not reached); an implausible map (it
        stretches the surface and leaves a far tail as no correct map between poses of one shape
        does: head sent to tail, one leg onto another).
      </Documentation>

      <InputProperty name="Input" command="SetInputConnection" port_index="0">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet"/>
        </DataTypeDomain>
        <Documentation short_help="The source surface (the Input of Point Morph).">
          The source point set: a triangle mesh or a point cloud. Its cells are passed to the output.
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
        <Documentation short_help="The surface to register onto (any point count and order).">
          The target point set or mesh, of any point count and order.
        </Documentation>
      </InputProperty>

      <!-- no range domain: the list widget would show it as "Value Range: [, ]" (there is no upper
           bound until the inputs are known); the filter checks the ids against both inputs -->
      <IntVectorProperty name="LandmarkPairs" label="Landmark Pairs" command="AddLandmarkPair"
        clean_command="RemoveAllLandmarkPairs" number_of_elements_per_command="2" repeat_command="1"
        number_of_elements="0">
        <Documentation
          short_help="Pairs (Input point id, Target point id) that must land on each other."
          long_help="Optional landmark pairs, two ids each: an Input point id and the Target point id it must land on (ids from the spreadsheet view or hover). For symmetric shapes and large pose changes.">
          Optional landmark pairs: each row an Input point id and the Target point id it must land
          on (ParaView shows point ids in the spreadsheet view and on hover). Each id may be used
          once per side. Three or more pairs also give the rigid start a candidate of their own.
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="ScaleFromArea" command="SetScaleFromArea" number_of_elements="1"
        default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation short_help="The surfaces are poses of one shape: scale by the ratio of their areas.">
          For two poses of one shape (an animal standing and sitting): the rigid start scales the
          Input by the ratio of the areas and keeps that scale, instead of fitting it (which shrinks
          an articulated Input into the Target). Leave off for different shapes (a sphere onto a
          cow).
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="PosesOfOneShape" command="SetPosesOfOneShape" number_of_elements="1"
        default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation short_help="The surfaces are poses of one shape: a second pass at the scale of the areas.">
          For two poses of one shape: after the first non-rigid pass, a second one whose rest shape
          is the Input scaled by the ratio of the areas and placed onto the first pass, pulled toward
          it at first and then free (a limb that the first pass left on the wrong place comes off it),
          then three settling stages without the pull, both passes over a gentler anneal (10 stages
          instead of 7). About 1.8 times the time (horse-01: mean error 2.5% to 1.0% of the
          diagonal; cat-01 3.8% to 2.4%; over five frames of each 1.0-2.6% and 2.4-2.8%). Leave off
          for different shapes.
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="PlacementsTried" command="SetPlacementsTried" number_of_elements="1"
        default_values="4" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="24"/>
        <Documentation
          short_help="How many rigid placements are each carried through the registration."
          long_help="How many rigid placements are each carried through the registration (its first pass): the intrinsic placement, then the best principal-axis placements; the map that folds and stretches the surface least is kept.">
          How many rigid placements are each carried through the registration (its first pass); the map that
          folds and stretches the surface least is kept (field data GlobalCandidate says which).
          First the intrinsic placement: each surface's wave kernel signature (a description of
          its shape about each point that bending does not change) matched between the two, and
          the placement most matches agree on. Then the best principal-axis placements (distinct
          orientations, ranked by their rigid residual), which alone cannot tell a horse's head
          from its tail: horse_ref onto a rearing horse-01 lands 3% of the diagonal off with the
          intrinsic placement, 48% (head to tail) with the principal axes alone. More also tries a
          symmetric shape's mirror placements, at the cost of one registration each. With Landmark
          Pairs one is carried: their fit decides.
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="SymmetricFlip" label="Symmetric Flip" command="SetSymmetricFlip"
        number_of_elements="1" default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation
          short_help="Swap the map's left and right (an Input whose left and right are mirror images)."
          long_help="For an Input whose left and right are mirror images: a map that came out with them swapped (the left leg on the Target's right leg) is swapped back. An Input with no mirror symmetry is an error.">
          For an Input whose left and right are mirror images (a body, an animal): a map that came
          out with them swapped, the left leg on the Target's right leg, is swapped back. Output
          point i becomes the map's value at the mirror image of Input point i, across the plane
          through the Input's centroid, normal to a principal axis, that mirrors it best. An Input
          whose mirror image lies more than one point spacing from it on average has no mirror
          symmetry: an error says so. Off by default.
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="NumberOfNodes" command="SetNumberOfNodes" number_of_elements="1"
        default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0"/>
        <Documentation short_help="Simulation nodes of the shell regulariser; 0 = automatic.">
          Simulation nodes of the shell regulariser. 0 (default) uses every point up to 1024 and
          1024 nodes chosen by hierarchical clustering above that; otherwise at least 25.
        </Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="CoverageRadius" command="SetCoverageRadius" number_of_elements="1"
        default_values="0.02" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="1e-6" max="1"/>
        <Documentation short_help="Radius (fraction of the Target's diagonal) of a covered Target point.">
          A Target point counts as covered (TargetCoverage) when an output point lies within this
          fraction of the Target's bounding-box diagonal.
        </Documentation>
      </DoubleVectorProperty>

      <Hints>
        <ShowInMenu category="PointMorph"/>
        <Visibility replace_input="0"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
