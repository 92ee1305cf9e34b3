<?xml version="1.0"?>
<ViewModel xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <Program xmlns="http://schemas.microsoft.com/robotics/authoring/2006/10/view.html">
    <Name xmlns="http://schemas.microsoft.com/robotics/authoring/2006/10/model.html">program</Name>
    <Activities xmlns="http://schemas.microsoft.com/robotics/authoring/2006/10/model.html">
      <Activity>
        <Name>activity</Name>
        <IsRoot>true</IsRoot>
        <State><Fields>
          <Field><Name>Count</Name><Type><ClrType><Name>System.Int32</Name></ClrType></Type></Field>
          <Field><Name>Label</Name><Type><ClrType><Name>System.String</Name></ClrType></Type></Field>
        </Fields></State>
        <Actions>
          <Action>
            <Name>Start</Name>
            <IsStartHandler>true</IsStartHandler>
            <Nodes>
              <Calculate><Name>data</Name><Expression>5</Expression></Calculate>
              <Choice><Name>if</Name><Conditions>
                <Condition><Name>big</Name><Test>value &gt; 3</Test></Condition>
                <Condition><Name>small</Name><Test>value &lt; 0</Test></Condition>
                <Else><Name>else</Name></Else>
              </Conditions></Choice>
              <Merge><Name>merge</Name><Sinks><Sink><Name>in1</Name></Sink><Sink><Name>in2</Name></Sink><Sink><Name>in3</Name></Sink></Sinks></Merge>
              <Set><Name>set</Name><Field>program.activity.StateType.Count</Field></Set>
              <Get><Name>get</Name><Field>program.activity.StateType.Count</Field></Get>
              <Calculate><Name>show</Name><Expression>Count + 1</Expression></Calculate>
            </Nodes>
            <Connections>
              <Connection><From>program.activity.Start.request</From><To>program.activity.Start.data.sink</To></Connection>
              <Connection><From>program.activity.Start.data.source</From><To>program.activity.Start.if.sink</To></Connection>
              <Connection><From>program.activity.Start.if.big.source</From><To>program.activity.Start.merge.in1</To></Connection>
              <Connection><From>program.activity.Start.if.small.source</From><To>program.activity.Start.merge.in2</To></Connection>
              <Connection><From>program.activity.Start.if.else.source</From><To>program.activity.Start.merge.in3</To></Connection>
              <Connection><From>program.activity.Start.merge.source</From><To>program.activity.Start.set.sink</To></Connection>
              <Connection><From>program.activity.Start.set.source</From><To>program.activity.Start.show.sink</To></Connection>
              <Connection><From>program.activity.Start.data.source</From><To>program.activity.Start.get.sink</To></Connection>
            </Connections>
          </Action>
        </Actions>
      </Activity>
    </Activities>
  </Program>
</ViewModel>
