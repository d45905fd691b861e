// Entry point of the C# binding tests: exit code 0 when every test passes.
using System;
using System.Collections.Generic;

namespace Mvfit.Tests
{
    public static class Program
    {
        static void Add(List<KeyValuePair<string, Action>> l, string name, Action a)
        {
            l.Add(new KeyValuePair<string, Action>(name, a));
        }

        public static int Main()
        {
            var t = new List<KeyValuePair<string, Action>>();
            Add(t, "version", CommonTests.VersionIsConsistent);
            Add(t, "bad log level", CommonTests.BadLogLevelIsInvalidArgument);
            Add(t, "errors per thread", CommonTests.ErrorsArePerThread);
            Add(t, "struct layouts", CameraTests.StructLayoutsMatchC);
            Add(t, "model counts", ModelTests.DefaultCounts);
            Add(t, "zero pose is rest", ModelTests.ZeroPoseIsRest);
            Add(t, "pose keeps bones, translation shifts", ModelTests.PoseKeepsBonesTranslationShifts);
            Add(t, "model error paths", ModelTests.ErrorPaths);
            Add(t, "model save/reload", ModelTests.SaveReload);
            Add(t, "model shared across threads", ModelTests.SharedAcrossThreads);
            Add(t, "layouts", CameraTests.Layouts);
            Add(t, "rigs and triangulation", CameraTests.RigsAndTriangulation);
            Add(t, "fitter options and params", FitTests.OptionsAndParams);
            Add(t, "fit 2D synthetic frame", FitTests.Fit2DRecoversSyntheticFrame);
            Add(t, "fit failures", FitTests.FitFailures);
            Add(t, "fitters in threads", FitTests.FittersInThreads);
            Add(t, "take refined closer to the truth", TakeTests.RefinedTakeIsCloserToTheTruth);
            Add(t, "take params and errors", TakeTests.ParamsAndErrors);
            Add(t, "keypoint file", RealDataTests.KeypointFile);
            Add(t, "export mesh and glb", RealDataTests.ExportMeshAndGlb);
            Add(t, "glb scene of two people", ExportTests.GlbSceneHoldsEveryPerson);
            Add(t, "glb options struct layout", GlbWriterTests.StructLayoutMatchesC);
            Add(t, "glb writer: body take streamed", GlbWriterTests.ABodyTakeStreamsToExportGlbsFile);
            Add(t, "log callback", RealDataTests.LogCallbackReceivesWarnings);
            Add(t, "Pose2Sim demo end to end", RealDataTests.Pose2SimDemo);
            Add(t, "offsets struct layouts", OffsetsTests.StructLayoutsMatchC);
            Add(t, "offsets planted, learned, applied", OffsetsTests.PlantedOffsetLearnedAndApplied);
            Add(t, "offsets bad inputs", OffsetsTests.BadInputs);
            Add(t, "Shelf ground truth loads", OffsetsTests.ShelfTruthLoads);
            Add(t, "multi-person struct layouts", MultiTests.StructLayoutsMatchC);
            Add(t, "two people tracked and fitted", MultiTests.TwoPeopleTrackedAndFitted);
            Add(t, "52-joint model fitted, any-size calls", WholeBodyTests.A52JointModelFitsAndReportsEveryJoint);
            Add(t, "SMPL-X face model: expression", WholeBodyTests.AnSmplxFaceModelReportsItsExpression);
            Add(t, "glb writer: expressions as morph targets", GlbWriterTests.ExpressionsBecomeMorphTargetsAndAWeightsTrack);
            Add(t, "glb writer: expression refusals", GlbWriterTests.ExpressionCountsTheWritersCannotTakeAreRefused);
            Add(t, "offsets on a 52-joint model", OffsetsTests.LearnedOnAnySkeleton);
            Add(t, "landmark triangles", WholeBodyTests.LandmarksReportTheirTriangles);
            Add(t, "whole-body layout parts", WholeBodyTests.WholeBodyLayoutsMarkTheirParts);
            Add(t, "MMPose files", WholeBodyTests.MmPoseFilesReadAsThroughTheCApi);
            return Runner.Run(t);
        }
    }
}
