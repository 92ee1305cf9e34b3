<?xml version="1.0"?>
<ViewModel xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <Program xmlns="http://schemas.microsoft.com/robotics/authoring/2006/10/view.html">
    <Name xmlns="http://schemas.microsoft.com/robotics/authoring/2006/10/model.html">program</Name>
    <Activities xmlns="http://schemas.microsoft.com/robotics/authoring/2006/10/model.html">
      <Activity>
        <Name>activity</Name>
        <IsRoot>true</IsRoot>
        <Actions>
          <Action>
            <Name>Start</Name>
            <IsStartHandler>true</IsStartHandler>
            <Nodes>
              <Calculate><Name>data</Name><Expression>2.5</Expression></Calculate>
              <Calculate><Name>twice</Name><Expression>value * 2 + 1</Expression></Calculate>
              <NoOp><Name>done</Name></NoOp>
            </Nodes>
            <Snippets />
            <Connections>
              <Connection><From>program.activity.Start.request</From><To>program.activity.Start.data.sink</To></Connection>
              <Connection><From>program.activity.Start.data.source</From><To>program.activity.Start.twice.sink</To></Connection>
              <Connection><From>program.activity.Start.twice.source</From><To>program.activity.Start.done.sink</To></Connection>
            </Connections>
          </Action>
        </Actions>
      </Activity>
    </Activities>
  </Program>
  <ProgramView>
    <Activities>
      <Activity>
        <Actions>
          <Action>
            <Model>program.activity.Start</Model>
            <Boxes>
              <Box><Left>100</Left><Top>50</Top><Calculate><Model>program.activity.Start.data</Model><Kind>Create</Kind><CreateKind><Type><Name>System.Double</Name></Type></CreateKind></Calculate></Box>
              <Box><Left>250</Left><Top>50</Top><Calculate><Model>program.activity.Start.twice</Model><Kind>Default</Kind></Calculate></Box>
              <Box><Left>400</Left><Top>50</Top><NoOp><Model>program.activity.Start.done</Model></NoOp></Box>
              <Box><Left>100</Left><Top>200</Top><Comment><Text>Doubles a number and adds one.</Text></Comment></Box>
            </Boxes>
          </Action>
        </Actions>
      </Activity>
    </Activities>
  </ProgramView>
</ViewModel>
